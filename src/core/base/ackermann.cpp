#include "fuzzy_walker/core/base/ackermann.h"

#include <algorithm>
#include <cmath>

namespace fuzzy_walker {
namespace core {

double AckermannGeometry::minTurnRadius() const { return wheelbase / (2.0 * std::tan(max_inner_angle)) + track / 2.0; }
double AckermannGeometry::spinRadius() const { return std::hypot(wheelbase / 2.0, track / 2.0); }

AckermannCommand toDoubleAckermann(double v, double omega, const AckermannGeometry& g, SpotTurnPolicy policy,
                                   SpinBytes spin_bytes) {
  AckermannCommand out;
  if (!std::isfinite(v) || !std::isfinite(omega)) return out;
  const bool moving = std::fabs(v) >= 1e-3;
  const bool turning = std::fabs(omega) >= 1e-3;
  if (!moving) {
    if (!turning) return out;
    if (policy == SpotTurnPolicy::Hold) {
      out.held = true;
      return out;
    }
    const double w = std::max(-g.max_spin_rate, std::min(g.max_spin_rate, omega));
    out.mode = ranger::MODE_SPIN;
    if (spin_bytes == SpinBytes::AngularField) out.frame.angular = w;
    else out.frame.lateral = w * g.spinRadius();
    out.achieved_omega = w;
    return out;
  }
  out.frame.linear = v;
  if (!turning) return out;
  // Centre of rotation on the lateral line through the base centre, R = v / omega (signed, left positive).
  double radius = std::fabs(v / omega);
  const double r_min = g.minTurnRadius();
  if (radius < r_min) {
    radius = r_min;
    out.turn_limited = true;
  }
  // inner wheel: L/2 ahead of the centre line and W/2 nearer the centre of rotation
  double inner = std::atan((g.wheelbase / 2.0) / (radius - g.track / 2.0));
  inner = std::min(inner, g.max_inner_angle);
  const double sign = (omega > 0) == (v > 0) ? 1.0 : -1.0;  // left when forward and turning CCW
  out.frame.steering = sign * inner;
  out.achieved_omega = ackermannYawRate(v, out.frame.steering, g);
  return out;
}

double ackermannYawRate(double v, double inner_angle, const AckermannGeometry& g) {
  if (!std::isfinite(v) || !std::isfinite(inner_angle) || std::fabs(inner_angle) < 1e-9) return 0.0;
  const double radius = (g.wheelbase / 2.0) / std::tan(std::fabs(inner_angle)) + g.track / 2.0;
  return (inner_angle > 0 ? 1.0 : -1.0) * v / radius;
}

void Odometry2D::update(const MotionState& fb, uint8_t motion_mode, double dt, const AckermannGeometry& g) {
  if (!(dt > 0.0) || !std::isfinite(dt) || !std::isfinite(fb.linear) || !std::isfinite(fb.angular) ||
      !std::isfinite(fb.steering) || !std::isfinite(fb.lateral))
    return;
  double vx = 0.0, vy = 0.0, w = 0.0;
  switch (motion_mode) {
    case ranger::MODE_SPIN:
      w = fb.angular;
      break;
    case ranger::MODE_PARALLEL:
      vx = fb.linear * std::cos(fb.steering);
      vy = fb.linear * std::sin(fb.steering);
      break;
    case ranger::MODE_PARK:
      break;
    default:  // Double Ackermann
      vx = fb.linear;
      w = ackermannYawRate(fb.linear, fb.steering, g);
  }
  // second order in dt: the heading at the middle of the step
  const double mid = yaw + 0.5 * w * dt;
  x += (vx * std::cos(mid) - vy * std::sin(mid)) * dt;
  y += (vx * std::sin(mid) + vy * std::cos(mid)) * dt;
  yaw = std::remainder(yaw + w * dt, 2.0 * M_PI);
  v = vx;
  omega = w;
}

}  // namespace core
}  // namespace fuzzy_walker
