#include "fuzzy_walker/ros/callback_thread.h"

#include <pthread.h>

#include <algorithm>
#include <boost/make_shared.hpp>
#include <cmath>
#include <exception>

namespace fuzzy_walker {
namespace {

constexpr double kIdleWait = 0.1;  // [s] the longest wait: how long stop() may wait for the thread
constexpr double kMinPeriod = 1e-4;  // [s] shorter periods are refused: the tick would leave the queue no time

bool validPeriod(double s) { return std::isfinite(s) && s >= kMinPeriod && s <= 3600.0; }

struct Nothing : ros::CallbackInterface {
  CallResult call() override { return Success; }
};

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

void CallbackThread::start(const std::string& name) {
  if (running_) return;
  running_ = true;
  thread_ = std::thread([this] { loop(); });
  pthread_setname_np(thread_.native_handle(), name.substr(0, 15).c_str());
}

void CallbackThread::loop() {
  while (running_) {
    std::function<void(double)> tick;
    double lateness = 0.0, wait = kIdleWait;
    {
      std::lock_guard<std::mutex> lock(periodic_mutex_);
      if (tick_) {
        const Clock::time_point now = Clock::now();
        if (now >= due_) {
          lateness = std::chrono::duration<double>(now - due_).count();
          due_ += period_;
          if (due_ <= now) due_ = now + period_;  // a period or more behind: no burst of missed ticks
          tick = tick_;
        } else {
          wait = std::min(wait, std::chrono::duration<double>(due_ - now).count());
        }
      }
    }
    if (tick) {
      // An exception would end the thread and std::terminate the manager; a tick that throws is reported and
      // the schedule goes on (the nodelets' ticks do not throw; RangerBase's driver stops the base by its own
      // timeout if its ticks stop doing their work).
      try {
        tick(lateness);
      } catch (const std::exception& e) {
        ROS_ERROR_THROTTLE(1.0, "CallbackThread: a periodic tick threw: %s", e.what());
      }
      // What was queued meanwhile runs before the next tick, without waiting: a tick longer than its period
      // would otherwise leave the queue unserved.
      queue_.callAvailable(ros::WallDuration());
      continue;
    }
    // Returns as soon as a callback is queued (and has run it), or after `wait`. roscpp waits on a condition
    // variable with a relative timeout (monotonic); the schedule is judged on steady_clock above either way,
    // so an early or late return only costs one more pass.
    queue_.callAvailable(ros::WallDuration(wait));
  }
}

void CallbackThread::wake() { queue_.addCallback(boost::make_shared<Nothing>(), 0); }

bool CallbackThread::startPeriodic(double period, std::function<void(double)> tick) {
  if (!validPeriod(period) || !tick) return false;
  {
    std::lock_guard<std::mutex> lock(periodic_mutex_);
    period_ = seconds(period);
    due_ = Clock::now() + period_;
    tick_ = std::move(tick);
  }
  wake();
  return true;
}

bool CallbackThread::rearmPeriodic(double delay) {
  if (!validPeriod(delay)) return false;
  {
    std::lock_guard<std::mutex> lock(periodic_mutex_);
    period_ = seconds(delay);
    due_ = Clock::now() + period_;
  }
  wake();
  return true;
}

void CallbackThread::stopPeriodic() {
  std::lock_guard<std::mutex> lock(periodic_mutex_);
  tick_ = nullptr;
}

void CallbackThread::stop() {
  running_ = false;
  queue_.disable();  // nothing queued from here on runs, and a waiting callAvailable returns
  if (thread_.joinable()) {
    if (thread_.get_id() == std::this_thread::get_id()) thread_.detach();  // from one of its own callbacks
    else thread_.join();
  }
  queue_.clear();
  stopPeriodic();
}

}  // namespace fuzzy_walker
