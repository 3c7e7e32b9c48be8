#pragma once
// Glue between ROS messages / reconfigure configs and the ROS-free core.
#include <fuzzy_walker/Skeleton.h>

#include "fuzzy_walker/core/body18.h"
#include "fuzzy_walker/core/fuzzy_engine.h"
#include "fuzzy_walker/core/walker_controller.h"

namespace fuzzy_walker {

/// Joints whose message is flagged invalid or has a non-finite coordinate are invalid in the core skeleton.
core::Skeleton3 toCore(const Skeleton& msg);

/// The admittance and limit fields shared by FuzzyControllerConfig and AdmittanceConfig.
template <class Config>
core::WalkerControllerParams controllerParams(const Config& c) {
  core::WalkerControllerParams p;
  p.linear = core::AdmittanceParams{c.linear_mass, c.linear_damping, c.linear_stiffness};
  p.angular = core::AdmittanceParams{c.angular_inertia, c.angular_damping, c.angular_stiffness};
  p.torque_window = c.torque_window;
  p.max_linear = c.max_linear;
  p.max_reverse = c.max_reverse;
  p.max_angular_dps = c.max_angular_dps;
  return p;
}

}  // namespace fuzzy_walker
