#include "fuzzy_walker/core/ft/handle.h"

#include <Eigen/Geometry>
#include <cmath>

namespace fuzzy_walker {
namespace core {

std::string validate(const HandleGeometry& g) {
  if (!g.rotation.allFinite() || !g.grip.allFinite()) return "rotation and grip must be finite";
  if ((g.rotation * g.rotation.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      std::fabs(g.rotation.determinant() - 1.0) > 1e-6)
    return "rotation must be a proper rotation matrix";
  if (g.force_axis < 0 || g.force_axis > 2 || g.torque_axis < 0 || g.torque_axis > 2) return "axes must be 0, 1 or 2";
  if (std::fabs(std::fabs(g.force_sign) - 1.0) > 1e-9 || std::fabs(std::fabs(g.torque_sign) - 1.0) > 1e-9)
    return "signs must be +1 or -1";
  return std::string();
}

bool HandleModel::configure(const HandleGeometry& g, std::string* why) {
  const std::string bad = validate(g);
  if (!bad.empty()) {
    if (why) *why = bad;
    return false;
  }
  g_ = g;
  return true;
}

bool HandleModel::update(const Wrench6& raw, double t, Wrench6* tared, HandleSample* out) {
  if (!tare_.apply(raw, tared)) {
    out->contact = contact_.update(NAN, NAN, t);
    return false;
  }
  const Eigen::Vector3d f(tared->at(0), tared->at(1), tared->at(2)), tau(tared->at(3), tared->at(4), tared->at(5));
  // the moment about the grip: what the hand applies once its push's lever arm is taken away
  const Eigen::Vector3d tau_grip = tau - g_.grip.cross(f);
  const Eigen::Vector3d fw = g_.rotation * f, tw = g_.rotation * tau, gw = g_.rotation * tau_grip;
  out->push = g_.force_sign * fw(g_.force_axis);
  out->vertical_load = -fw(2);  // the hand presses down: -z in the walker frame
  out->yaw_torque = g_.torque_sign * tw(g_.torque_axis);
  out->grip_torque = g_.torque_sign * gw(g_.torque_axis);
  out->contact = contact_.update(out->push, out->vertical_load, t);
  out->effort = contact_.effort();
  return true;
}

}  // namespace core
}  // namespace fuzzy_walker
