#include "fuzzy_walker/core/ft/handle_average.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fuzzy_walker {
namespace core {

namespace {
constexpr double kMinCoalesceSleep = 0.001;  // [s] a shorter sleep saves no wake-up at 1 kHz
}  // namespace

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

double OutputGate::nextDue() const {
  return period_ > 0.0 && started_ ? next_ : std::numeric_limits<double>::quiet_NaN();
}

double coalesceSleep(double next_due, double now, double margin, double max_sleep) {
  if (!std::isfinite(next_due) || !std::isfinite(now) || !std::isfinite(margin) || !std::isfinite(max_sleep) ||
      margin < 0.0 || max_sleep <= 0.0)
    return 0.0;
  const double sleep = std::min(next_due - margin - now, max_sleep);
  return sleep >= kMinCoalesceSleep ? sleep : 0.0;
}

}  // namespace core
}  // namespace fuzzy_walker
