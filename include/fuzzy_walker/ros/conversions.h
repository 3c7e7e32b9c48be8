#pragma once
// Glue between ROS messages / reconfigure configs and the ROS-free core.
#include <fuzzy_walker/HandleInput.h>
#include <fuzzy_walker/Skeleton.h>
#include <geometry_msgs/WrenchStamped.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "fuzzy_walker/core/body/body18.h"
#include "fuzzy_walker/core/ft/contact.h"
#include "fuzzy_walker/core/safety/supervisor.h"
#include "fuzzy_walker/core/ft/wrench_tare.h"

namespace fuzzy_walker {

/// A wrench message from the core's [Fx Fy Fz Tx Ty Tz] (N, N m): ft/raw of the driver, ft/wrench of the stage.
inline geometry_msgs::WrenchStamped::ConstPtr wrenchMsg(const core::Wrench6& w, const ros::Time& stamp,
                                                        const std::string& frame) {
  geometry_msgs::WrenchStamped::Ptr m(new geometry_msgs::WrenchStamped);
  m->header.stamp = stamp;
  m->header.frame_id = frame;
  m->wrench.force.x = w[0];
  m->wrench.force.y = w[1];
  m->wrench.force.z = w[2];
  m->wrench.torque.x = w[3];
  m->wrench.torque.y = w[4];
  m->wrench.torque.z = w[5];
  return m;
}

/// HandleInput's contact as the core's; a value that is none of the CONTACT_* constants is doubt.
inline core::Contact contactOf(const HandleInput& h) {
  switch (h.contact) {
    case HandleInput::CONTACT_HELD: return core::Contact::Held;
    case HandleInput::CONTACT_RELEASED: return core::Contact::Released;
    default: return core::Contact::Doubtful;
  }
}

/// Joints whose message is flagged invalid or has a non-finite coordinate are invalid in the core skeleton.
core::Skeleton3 toCore(const Skeleton& msg);

/// The core's safety parameters from a SafetyConfig (Safety.cfg gives turn rates in deg/s, the core takes rad/s).
/// The supervisor nodelet and the cfg test both use this one conversion.
template <class Config>
core::SafetyParams safetyParams(const Config& c) {
  constexpr double kDeg = M_PI / 180.0;
  core::SafetyParams p;
  p.deadman_force = c.deadman_force;
  p.deadman_hold = c.deadman_hold;
  p.ft_timeout = c.ft_timeout;
  p.vision_timeout = c.vision_timeout;
  p.base_timeout = c.base_timeout;
  p.max_linear = c.max_linear;
  p.max_reverse = c.max_reverse;
  p.max_angular = c.max_angular_dps * kDeg;
  p.degraded_max_linear = c.degraded_max_linear;
  p.linear_accel = c.linear_accel;
  p.linear_decel = c.linear_decel;
  p.linear_jerk = c.linear_jerk;
  p.angular_accel = c.angular_accel_dps * kDeg;
  p.fault_linear_decel = c.fault_linear_decel;
  p.fault_angular_decel = c.fault_angular_decel_dps * kDeg;
  p.max_push = c.max_push;
  p.max_load = c.max_load;
  p.max_load_rate = c.max_load_rate;
  return p;
}

}  // namespace fuzzy_walker
