#include "fuzzy_walker/ros/callback_thread.h"

#include <pthread.h>

#include <algorithm>
#include <boost/make_shared.hpp>
#include <cmath>
#include <exception>
#include <map>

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

std::shared_ptr<CallbackThread> CallbackThread::shared(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<CallbackThread>> threads;  // weak: the last holder ends the thread
  std::lock_guard<std::mutex> lock(mutex);
  std::shared_ptr<CallbackThread> t = threads[name].lock();
  if (!t) {
    t = std::make_shared<CallbackThread>();
    t->start(name);
    threads[name] = t;
  }
  return t;
}

void CallbackThread::start(const std::string& name) {
  if (running_) return;
  running_ = true;
  thread_ = std::thread([this] { loop(); });
  thread_id_ = thread_.get_id();
  pthread_setname_np(thread_.native_handle(), name.substr(0, 15).c_str());
}

void CallbackThread::loop() {
  while (running_) {
    std::function<void(double)> tick;
    double lateness = 0.0, wait = kIdleWait;
    {
      std::lock_guard<std::mutex> lock(periodic_mutex_);
      auto next = std::min_element(periodic_.begin(), periodic_.end(),
                                   [](const Periodic& a, const Periodic& b) { return a.due < b.due; });
      if (next != periodic_.end()) {
        const Clock::time_point now = Clock::now();
        if (now >= next->due) {
          lateness = std::chrono::duration<double>(now - next->due).count();
          next->due += next->period;
          // a period or more behind: no burst of missed ticks, and back onto a partner's phase if it has one
          if (next->due <= now) next->due = alignedDue(next->id, next->period, now, now + next->period);
          tick = next->tick;
          ticking_ = next->id;
        } else {
          wait = std::min(wait, std::chrono::duration<double>(next->due - now).count());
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
      {
        std::lock_guard<std::mutex> lock(periodic_mutex_);
        ticking_ = 0;
      }
      tick_done_.notify_all();
      // What was queued meanwhile (a command the tick published to a nodelet on this thread, too) runs before
      // the next tick, without waiting: a tick longer than its period would otherwise leave the queue unserved.
      queue_.callAvailable(ros::WallDuration());
      continue;
    }
    // Returns as soon as a callback is queued (and has run it), or after `wait`. roscpp waits on a condition
    // variable with a relative timeout (monotonic); the schedule is judged on steady_clock above either way,
    // so an early or late return only costs one more pass.
    queue_.callAvailable(ros::WallDuration(wait));
  }
}

CallbackThread::Clock::time_point CallbackThread::alignedDue(TickId id, Clock::duration period, Clock::time_point now,
                                                           Clock::time_point otherwise) const {
  for (const Periodic& p : periodic_)
    if (p.id != id && p.period == period && p.due > now && p.due <= now + period) return p.due;
  return otherwise;
}

void CallbackThread::wake() { queue_.addCallback(boost::make_shared<Nothing>(), 0); }

CallbackThread::TickId CallbackThread::addPeriodic(double period, std::function<void(double)> tick) {
  if (!validPeriod(period) || !tick) return 0;
  TickId id;
  {
    std::lock_guard<std::mutex> lock(periodic_mutex_);
    id = next_id_++;
    const Clock::time_point now = Clock::now();
    periodic_.push_back(Periodic{id, std::move(tick), seconds(period), alignedDue(id, seconds(period), now, now + seconds(period))});
  }
  wake();
  return id;
}

bool CallbackThread::rearmPeriodic(TickId id, double delay) {
  if (!validPeriod(delay)) return false;
  {
    std::lock_guard<std::mutex> lock(periodic_mutex_);
    auto p = std::find_if(periodic_.begin(), periodic_.end(), [id](const Periodic& q) { return q.id == id; });
    if (p == periodic_.end()) return false;
    p->period = seconds(delay);
    p->due = Clock::now() + p->period;
  }
  wake();
  return true;
}

void CallbackThread::removePeriodic(TickId id) {
  std::unique_lock<std::mutex> lock(periodic_mutex_);
  periodic_.erase(std::remove_if(periodic_.begin(), periodic_.end(), [id](const Periodic& q) { return q.id == id; }),
                  periodic_.end());
  // from the tick itself (or another callback on this thread) the one in progress is the caller: no wait
  if (std::this_thread::get_id() == thread_id_) return;
  tick_done_.wait(lock, [&] { return ticking_ != id; });
}

void CallbackThread::stop() {
  running_ = false;
  queue_.disable();  // nothing queued from here on runs, and a waiting callAvailable returns
  if (thread_.joinable()) {
    if (thread_.get_id() == std::this_thread::get_id()) thread_.detach();  // from one of its own callbacks
    else thread_.join();
  }
  queue_.clear();
  std::lock_guard<std::mutex> lock(periodic_mutex_);
  periodic_.clear();
  ticking_ = 0;
  tick_done_.notify_all();
}

std::shared_ptr<CallbackThread> controlThread(const std::string& shared_name, const std::string& own_name) {
  if (!shared_name.empty()) return CallbackThread::shared(shared_name);
  auto t = std::make_shared<CallbackThread>();
  t->start(own_name);
  return t;
}

}  // namespace fuzzy_walker
