#pragma once
// The clock of every watchdog and timeout that guards motion. On the walker it is monotonic (steady_clock):
// ros::Time and ros::WallTime follow CLOCK_REALTIME, which steps when NTP or a user sets the clock, and after a
// step back a stale input would count as fresh. Under a simulated clock (use_sim_time) it is ROS time, the clock
// the simulation means. Seconds; only differences of it mean anything.
#include <ros/ros.h>

#include <chrono>

namespace fuzzy_walker {

inline double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

inline double guardNow() { return ros::Time::isSimTime() ? ros::Time::now().toSec() : steadySeconds(); }

/// A periodic watchdog timer on the guard clock: a ros::SteadyTimer on the walker, a ros::Timer under a simulated
/// clock (which then ticks at the simulated rate).
class GuardTimer {
 public:
  template <class Callback>
  void start(ros::NodeHandle& nh, double period, Callback cb) {
    if (ros::Time::isSimTime()) {
      timer_ = nh.createTimer(ros::Duration(period), [cb](const ros::TimerEvent&) { cb(); });
    } else {
      steady_ = nh.createSteadyTimer(ros::WallDuration(period), [cb](const ros::SteadyTimerEvent&) { cb(); });
    }
  }
  void stop() {
    timer_.stop();
    steady_.stop();
  }

 private:
  ros::Timer timer_;
  ros::SteadyTimer steady_;
};

}  // namespace fuzzy_walker
