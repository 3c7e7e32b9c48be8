#pragma once
// The clock of every watchdog and timeout that guards motion. On the walker it is monotonic (steady_clock):
// ros::Time and ros::WallTime follow CLOCK_REALTIME, which steps when NTP or a user sets the clock, and after a
// step back a stale input would count as fresh. Under a simulated clock (use_sim_time) it is ROS time, the clock
// the simulation means. Seconds; only differences of it mean anything.
#include <ros/ros.h>

#include <algorithm>
#include <chrono>

#include "fuzzy_walker/ros/callback_thread.h"

namespace fuzzy_walker {

inline double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

inline double watchdogNow() { return ros::Time::isSimTime() ? ros::Time::now().toSec() : steadySeconds(); }

/// Whether an input received at `received` is fresh at `now` (both on the watchdog clock): no older than `timeout`,
/// not counting `lateness`, the time the judging callback ran behind its schedule (a stall of this process is
/// not the input's fault: after it, the input's queued messages and the late tick race). An input from "after
/// now" (the clock went back) is not fresh.
inline bool freshWithin(double now, double received, double lateness, double timeout) {
  const double age = now - received;
  return age >= 0.0 && std::max(0.0, age - std::max(0.0, lateness)) <= timeout;
}

/// A periodic watchdog timer on the watchdog clock: a ros::SteadyTimer on the walker, a ros::Timer under a simulated
/// clock (which then ticks at the simulated rate). The callback gets how late it runs [s, >= 0].
class WatchdogTimer {
 public:
  WatchdogTimer() = default;
  WatchdogTimer(const WatchdogTimer&) = delete;
  WatchdogTimer& operator=(const WatchdogTimer&) = delete;
  ~WatchdogTimer() { stop(); }  // the thread it ticks on outlives it (declared before it in the nodelets)
  template <class Callback>
  void start(ros::NodeHandle& nh, double period, Callback cb) {
    if (ros::Time::isSimTime()) {
      timer_ = nh.createTimer(ros::Duration(period), [cb](const ros::TimerEvent& e) {
        cb(std::max(0.0, (e.current_real - e.current_expected).toSec()));
      });
    } else {
      steady_ = nh.createSteadyTimer(ros::WallDuration(period), [cb](const ros::SteadyTimerEvent& e) {
        cb(std::max(0.0, (e.current_real - e.current_expected).toSec()));
      });
    }
  }
  /// The same, run by `thread` (callback_thread.h): on the walker the thread waits for the tick itself, on the
  /// monotonic clock, instead of a ros::SteadyTimer's thread handing it over; under a simulated clock a
  /// ros::Timer on the thread's queue. `nh` gives the namespace.
  template <class Callback>
  void start(CallbackThread& thread, const ros::NodeHandle& nh, double period, Callback cb) {
    if (ros::Time::isSimTime()) {
      ros::NodeHandle on_thread = thread.nodeHandle(nh);
      start(on_thread, period, cb);
    } else {
      stop();  // one tick per WatchdogTimer, also when it is started again
      thread_ = &thread;
      // the nodelets check their rates first; a period refused here would leave no watchdog, so say so
      tick_ = thread.addPeriodic(period, cb);
      if (!tick_) ROS_FATAL("WatchdogTimer: period %g s refused: no watchdog tick", period);
    }
  }
  /// The next tick in `delay` [s] from now, then every `delay` until the next rearm (a tick that sets its own
  /// phase calls it every time).
  void rearm(double delay) {
    if (timer_.isValid()) timer_.setPeriod(ros::Duration(delay), true);
    if (steady_.isValid()) steady_.setPeriod(ros::WallDuration(delay), true);
    if (thread_ && tick_) thread_->rearmPeriodic(tick_, delay);
  }
  /// No tick starts after this returns, and one in progress on another thread has finished.
  void stop() {
    timer_.stop();
    steady_.stop();
    if (thread_ && tick_) thread_->removePeriodic(tick_);
    tick_ = 0;
  }

 private:
  CallbackThread* thread_{nullptr};
  CallbackThread::TickId tick_{0};
  ros::Timer timer_;
  ros::SteadyTimer steady_;
};

}  // namespace fuzzy_walker
