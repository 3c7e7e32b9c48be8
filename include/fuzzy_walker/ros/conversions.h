#pragma once
// Glue between ROS messages / reconfigure configs and the ROS-free core.
#include <fuzzy_walker/HandleInput.h>
#include <fuzzy_walker/Skeleton.h>
#include <geometry_msgs/WrenchStamped.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "fuzzy_walker/core/body18.h"
#include "fuzzy_walker/core/contact.h"
#include "fuzzy_walker/core/fuzzy_engine.h"
#include "fuzzy_walker/core/safety.h"
#include "fuzzy_walker/core/user_profile.h"
#include "fuzzy_walker/core/walker_controller.h"
#include "fuzzy_walker/core/wrench_tare.h"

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

/// The admittance and limit fields shared by FuzzyControllerConfig and AdmittanceConfig.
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
  return p;
}

template <class Config>
core::WalkerControllerParams controllerParams(const Config& c) {
  core::WalkerControllerParams p;
  p.linear = core::AdmittanceParams{c.linear_mass, c.linear_damping, c.linear_stiffness};
  p.angular = core::AdmittanceParams{c.angular_inertia, c.angular_damping, c.angular_stiffness};
  p.torque_window = c.torque_window;
  p.max_linear = c.max_linear;
  p.max_reverse = c.max_reverse;
  p.max_angular = c.max_angular_dps * M_PI / 180.0;  // the cfg speaks deg/s
  // A name the core does not know becomes a value core::validate() refuses, so configure() reports it.
  if (!core::parseTorqueSource(c.torque_source, &p.torque_source)) p.torque_source = static_cast<core::TorqueSource>(-1);
  return p;
}

/// The adaptation group of a FuzzyControllerConfig (adapt_*: core::MiddleAdaptationParams).
template <class Config>
core::MiddleAdaptationParams adaptationParams(const Config& c) {
  core::MiddleAdaptationParams p;
  p.enabled = c.adapt_middle;
  p.time_constant = c.adapt_time_constant;
  p.max_offset = c.adapt_max_offset;
  p.max_turn_rate = c.adapt_max_turn_rate;
  p.min_push = c.adapt_min_push;
  p.hold_time = c.adapt_hold_time;
  return p;
}

/// All a FuzzyControllerConfig gives the controller: controllerParams(), the adaptation and the turn smoothing.
template <class Config>
core::WalkerControllerParams fuzzyControllerParams(const Config& c) {
  core::WalkerControllerParams p = controllerParams(c);
  p.adaptation = adaptationParams(c);
  p.turn_time_constant = c.turn_time_constant;
  return p;
}

/// The profile part of a FuzzyControllerConfig: the cfg keys are the profile's names (angle_low_center, ...).
template <class Config>
core::UserProfile userProfile(const Config& c, core::Side side) {
  core::UserProfile p;
  p.side = side;
  p.angle_low = {c.angle_low_center, c.angle_low_width};
  p.angle_middle = {c.angle_middle_center, c.angle_middle_width};
  p.angle_high = {c.angle_high_center, c.angle_high_width};
  p.torque_negative = {c.torque_negative_center, c.torque_negative_width};
  p.torque_neutral = {c.torque_neutral_center, c.torque_neutral_width};
  p.torque_positive = {c.torque_positive_center, c.torque_positive_width};
  return p;
}

/// The whole FIS of a FuzzyControllerConfig: the profile's terms, the steering terms and universe, and the rule
/// table (written for a right arm in the cfg; mirrored for a left one).
template <class Config>
core::FuzzySystem fuzzySystem(const Config& c, core::Side side) {
  core::FuzzySystem f = core::makeSystem(userProfile(c, side));
  f.steer = {{{"SharpRight", c.steer_sharp_right_center, c.steer_sharp_right_width},
              {"GentleRight", c.steer_gentle_right_center, c.steer_gentle_right_width},
              {"Straight", c.steer_straight_center, c.steer_straight_width},
              {"GentleLeft", c.steer_gentle_left_center, c.steer_gentle_left_width},
              {"SharpLeft", c.steer_sharp_left_center, c.steer_sharp_left_width}}};
  f.steer_min = -c.steer_universe;
  f.steer_max = c.steer_universe;
  f.steer_limit = std::min(90.0, c.steer_universe);
  f.rules = {{{{c.rule_low_negative, c.rule_low_neutral, c.rule_low_positive}},
              {{c.rule_middle_negative, c.rule_middle_neutral, c.rule_middle_positive}},
              {{c.rule_high_negative, c.rule_high_neutral, c.rule_high_positive}}}};
  if (side == core::Side::Left) f.rules = core::mirrorRules(f.rules);
  return f;
}

}  // namespace fuzzy_walker
