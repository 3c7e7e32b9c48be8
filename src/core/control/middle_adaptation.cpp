#include "fuzzy_walker/core/control/middle_adaptation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fuzzy_walker {
namespace core {

std::string validate(const MiddleAdaptationParams& p) {
  std::ostringstream w;
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(p.time_constant)) w << "adaptation time_constant must be finite and > 0 s";
  else if (!std::isfinite(p.max_offset) || p.max_offset < 0.0) w << "adaptation max_offset must be finite and >= 0 deg";
  else if (!positive(p.max_turn_rate)) w << "adaptation max_turn_rate must be finite and > 0 deg/s";
  else if (!std::isfinite(p.min_push) || p.min_push < 0.0) w << "adaptation min_push must be finite and >= 0 N";
  else if (!std::isfinite(p.hold_time) || p.hold_time < 0.0) w << "adaptation hold_time must be finite and >= 0 s";
  return w.str();
}

void MiddleAdaptation::configure(const MiddleAdaptationParams& p, double calibrated) {
  const bool restart = !have_ || calibrated != calibrated_ || !p.enabled;
  p_ = p;
  calibrated_ = calibrated;
  have_ = true;
  if (restart) reset();
  offset_ = std::max(-p_.max_offset, std::min(p_.max_offset, offset_));  // a tighter bound applies at once
}

void MiddleAdaptation::reset() {
  offset_ = 0.0;
  straight_for_ = 0.0;
  turn_average_ = 0.0;
  learning_ = false;
}

double MiddleAdaptation::step(const std::array<GaussianTerm, 3>& angle, double angle_deg, double push,
                              double turn_rate_dps, double dt) {
  learning_ = false;
  if (!p_.enabled || !(dt > 0.0) || !std::isfinite(dt) || !std::isfinite(angle_deg) || !std::isfinite(push) ||
      !std::isfinite(turn_rate_dps)) {
    straight_for_ = turn_average_ = 0.0;
    return offset_;
  }
  // walking straight: a sustained push, and the turn rate small on average over hold_time
  turn_average_ += (p_.hold_time > 0.0 ? 1.0 - std::exp(-dt / p_.hold_time) : 1.0) * (turn_rate_dps - turn_average_);
  const bool straight = push >= p_.min_push && std::fabs(turn_average_) <= p_.max_turn_rate;
  straight_for_ = straight ? straight_for_ + dt : 0.0;
  if (straight_for_ < p_.hold_time) return offset_;
  // and Middle the strongest angle term now, as the law in force reads the abduction: the user means straight
  const double a = angle_deg - offset_;
  auto membership = [&](int i) {
    const double z = (a - angle[i].center) / angle[i].width;
    return std::exp(-0.5 * z * z);
  };
  const double m = membership(MIDDLE);
  if (m < membership(LOW) || m < membership(HIGH)) return offset_;
  learning_ = true;
  // first-order tracking of the posture, exact for a constant posture over dt
  offset_ += (1.0 - std::exp(-dt / p_.time_constant)) * (angle_deg - centre());
  offset_ = std::max(-p_.max_offset, std::min(p_.max_offset, offset_));
  return offset_;
}

}  // namespace core
}  // namespace fuzzy_walker
