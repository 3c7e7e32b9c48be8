#include "fuzzy_walker/ros/base_interlock.h"

#include <ros/master.h>
#include <xmlrpcpp/XmlRpcValue.h>

namespace fuzzy_walker {

void BaseInterlock::init(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& link, bool real, Hooks hooks) {
  hooks_ = std::move(hooks);
  pnh.param<std::string>("commander", commander_, ros::this_node::getName());
  if (commander_.empty()) commander_ = ros::this_node::getName();
  interface_pub_ = nh.advertise<std_msgs::String>("base/interface", 1, true);
  std_msgs::String::Ptr which(new std_msgs::String);
  which->data = link;
  interface_pub_.publish(std_msgs::String::ConstPtr(which));
  if (real) {
    synthetic_sub_ = nh.subscribe("sim/synthetic_source", 10, &BaseInterlock::syntheticCb, this);
    hooks_.hold(kStartHold);  // time for a latched announcement to reach us before any motion
  }
  ROS_INFO("base interlock: %s executes commands from %s only", link.c_str(), commander_.c_str());
}

void BaseInterlock::syntheticCb(const std_msgs::String::ConstPtr& m) {
  const std::string why = "refusing to drive the real base: synthetic input source '" + m->data +
                          "' is on this ROS master (stop it, then restart the base driver)";
  hooks_.inhibit(why);
  ROS_ERROR_THROTTLE(5.0, "base interlock: %s", why.c_str());
}

bool BaseInterlock::accept(const std::string& publisher, double now) {
  if (publisher.empty() || publisher == commander_) {
    std::lock_guard<std::mutex> lock(mutex_);
    return !blocked_;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    messaged_[publisher] = now;
  }
  update(0, now);
  return false;
}

void BaseInterlock::check(const ros::Subscriber& sub, double now) {
  const uint32_t connected = sub.getNumPublishers();
  bool ask_master = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    topic_ = sub.getTopic();
    ask_master = now - last_master_ >= kMasterPeriod || now < last_master_ || (connected > 1 && listed_.empty());
    if (ask_master) last_master_ = now;
  }
  if (ask_master) {
    // the master's list of the topic's publishers: the names of what connects (a connection alone has none)
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    if (ros::master::execute("getSystemState", args, result, payload, false) && payload.size() > 0) {
      std::set<std::string> listed;
      XmlRpc::XmlRpcValue& publishers = payload[0];
      for (int i = 0; i < publishers.size(); ++i) {
        if (static_cast<std::string>(publishers[i][0]) != sub.getTopic()) continue;
        for (int j = 0; j < publishers[i][1].size(); ++j) {
          const std::string node = publishers[i][1][j];
          if (node != commander_) listed.insert(node);
        }
      }
      std::lock_guard<std::mutex> lock(mutex_);
      listed_ = listed;  // the master knows who is still there; a failed query keeps the last answer
    }
  }
  update(connected, now);
}

// Intruders: those the master lists on the topic, those that sent within kClearAfter, and one more connection
// than the commander's while the master has not named it yet. Blocked while there is one, and for kClearAfter
// after the last.
void BaseInterlock::update(uint32_t connected, double now) {
  std::set<std::string> names;
  std::string text;
  bool block = false, unblock = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    names = listed_;
    for (auto it = messaged_.begin(); it != messaged_.end();) {
      if (now - it->second <= kClearAfter && now >= it->second) {
        names.insert(it->first);
        ++it;
      } else {
        it = messaged_.erase(it);
      }
    }
    if (connected > 1 && names.empty()) names.insert("(a second publisher, name not yet known)");
    if (!names.empty()) {
      last_seen_ = now;
      intruders_ = names;
      block = true;
    } else if (blocked_ && (now - last_seen_ >= kClearAfter || now < last_seen_)) {
      intruders_.clear();
      unblock = true;
    }
    if (block) {
      for (const std::string& n : intruders_) text += (text.empty() ? "" : ", ") + n;
      text = "intruder: " + text;
    }
    if (block && !blocked_) ROS_ERROR("base interlock: %s on %s: stopping (only %s commands this base)", text.c_str(),
                                      topic_.c_str(), commander_.c_str());
    if (unblock) ROS_WARN("base interlock: the intruder is gone; the walker needs re-arming");
    blocked_ = block || (blocked_ && !unblock);
  }
  if (block) hooks_.block(text);
  if (unblock) hooks_.unblock();
}

std::string BaseInterlock::intruders() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string text;
  for (const std::string& n : intruders_) text += (text.empty() ? "" : ", ") + n;
  return text.empty() ? text : "intruder: " + text;
}

}  // namespace fuzzy_walker
