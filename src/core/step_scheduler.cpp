#include "fuzzy_walker/core/step_scheduler.h"

#include <algorithm>

namespace fuzzy_walker {
namespace core {

StepScheduler::StepScheduler(double rate_hz, Mode mode, double max_step)
    : period_(rate_hz > 0 ? 1.0 / rate_hz : 0.02), max_step_(max_step > 0 ? max_step : 0.1), mode_(mode),
      sample_interval_(0.05 * period_) {}

bool StepScheduler::onSample(double now) {
  if (have_sample_ && now > last_sample_) {
    const double gap = std::min(now - last_sample_, period_);
    sample_interval_ += 0.05 * (gap - sample_interval_);
  }
  have_sample_ = true;
  last_sample_ = now;
  if (mode_ == Mode::EverySample) return true;
  // a sample this close before the instant counts as on time (the next one would come too late)
  const double early = std::min(0.5 * sample_interval_, 0.25 * period_);
  return !have_step_ || now >= next_step_ - early || now < last_step_;
}

bool StepScheduler::onTimer(double now) const {
  if (have_step_ && now < last_step_) return true;  // the clock went back: step, and start over
  const bool stopped = !have_sample_ || now - last_sample_ > period_;
  return stopped && (!have_step_ || now - last_step_ >= 0.5 * period_);
}

double StepScheduler::step(double now) {
  double dt = period_;
  if (have_step_ && now >= last_step_) dt = std::min(now - last_step_, max_step_);
  // the next control instant: one period on, or a period from now when the schedule fell behind (a stall)
  next_step_ = !have_step_ || now - next_step_ > 0.5 * period_ || now < last_step_ ? now + period_ : next_step_ + period_;
  have_step_ = true;
  last_step_ = now;
  return dt;
}

StallClock::StallClock(double expected_gap) : expected_gap_(expected_gap > 0 ? expected_gap : 0.04) {}

double StallClock::onCallback(double now) {
  if (have_ && now - last_ > expected_gap_) total_ += now - last_ - expected_gap_;
  have_ = true;
  last_ = now;
  return total_;
}

}  // namespace core
}  // namespace fuzzy_walker
