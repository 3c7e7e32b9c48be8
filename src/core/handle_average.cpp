#include "fuzzy_walker/core/handle_average.h"

#include <algorithm>
#include <cmath>

namespace fuzzy_walker {
namespace core {

void HandleAverager::add(const HandleSample& s) {
  push_ += s.push;
  load_ += s.vertical_load;
  yaw_ += s.yaw_torque;
  grip_ += s.grip_torque;
  effort_ += s.effort;
  contact_ = n_ == 0 ? s.contact : std::min(contact_, s.contact);  // Released < Doubtful < Held
  ++n_;
}

bool HandleAverager::take(HandleSample* out) {
  if (n_ == 0) return false;
  const double k = 1.0 / static_cast<double>(n_);
  out->push = push_ * k;
  out->vertical_load = load_ * k;
  out->yaw_torque = yaw_ * k;
  out->grip_torque = grip_ * k;
  out->effort = effort_ * k;
  out->contact = contact_;
  *this = HandleAverager();
  return true;
}

bool OutputGate::configure(double rate_hz) {
  if (!std::isfinite(rate_hz) || rate_hz < 0.0) return false;
  period_ = rate_hz > 0.0 ? 1.0 / rate_hz : 0.0;
  started_ = false;
  return true;
}

bool OutputGate::due(double t) {
  if (period_ <= 0.0) return true;
  // a millionth of a period: sample stamps that land on the due time up to rounding close the window there
  const double eps = 1e-6 * period_;
  if (!started_ || t < next_ - period_ - eps || t > next_ + period_) {
    started_ = true;
    next_ = t + period_;
    return true;
  }
  if (t + eps < next_) return false;
  next_ += period_;
  return true;
}

}  // namespace core
}  // namespace fuzzy_walker
