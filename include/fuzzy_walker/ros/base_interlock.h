#pragma once
// The interlocks every base driver of this stack keeps (doc/base.md, "The base contract"), in one piece so that a
// second base driver has them too:
// - it names its link on base/interface (latched): synthetic input sources stop when it says socketcan;
// - a real base (`real`) holds still for its first second, listening, and refuses motion for good once a
//   synthetic input source announces itself on sim/synthetic_source;
// - it executes commands only from its commander (~commander, a node name; default this process's node, i.e. the
//   nodelet manager the safety supervisor runs in): any other publisher connected to, or sending on, its command
//   topic blocks motion and is named ("intruder: /node") until it has been gone for a second. The walker is
//   disarmed meanwhile (the base reports unhealthy), so motion needs re-arming after it.
// Threads: accept() from the command callback's thread, check() from any one other thread; both are locked.
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>

namespace fuzzy_walker {

class BaseInterlock {
 public:
  /// What the interlock does to the driver.
  struct Hooks {
    std::function<void(const std::string& why)> inhibit;  // refuse motion for good
    std::function<void(const std::string& why)> block;    // refuse motion until unblock()
    std::function<void()> unblock;
    std::function<void(double seconds)> hold;             // zero frames only for this long from now
  };
  /// `link`: "socketcan:can0", "inproc:<wire>", "unix:<wire>"; `real`: the link reaches a real base.
  void init(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& link, bool real, Hooks hooks);
  /// A command from `publisher` (the message's caller id) at `now` [s, monotonic]: true when it may be executed.
  bool accept(const std::string& publisher, double now);
  /// The publishers connected to the command topic `sub` against the commander, at `now` [s, monotonic]: call
  /// often (the connection count is cheap, so a connection shows within a tick); the names come from the master
  /// at most every kMasterPeriod (they then name the intruder), and an intruder gone for kClearAfter unblocks.
  void check(const ros::Subscriber& sub, double now);
  const std::string& commander() const { return commander_; }
  /// "" when none, else "intruder: /a, /b".
  std::string intruders() const;

  static constexpr double kStartHold = 1.0;     // [s] a real base listens this long before any motion
  static constexpr double kMasterPeriod = 0.5;  // [s]
  static constexpr double kClearAfter = 1.0;    // [s]

 private:
  void syntheticCb(const std_msgs::String::ConstPtr& m);
  void update(uint32_t connected, double now);
  Hooks hooks_;
  std::string commander_, topic_;
  mutable std::mutex mutex_;
  std::set<std::string> intruders_, listed_;  // in force; the master's last answer
  std::map<std::string, double> messaged_;    // senders that are not the commander -> last message [s]
  double last_seen_{-1e9}, last_master_{-1e9};
  bool blocked_{false};
  ros::Publisher interface_pub_;
  ros::Subscriber synthetic_sub_;
};

}  // namespace fuzzy_walker
