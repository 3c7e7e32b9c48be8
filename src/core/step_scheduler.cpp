#include "fuzzy_walker/core/step_scheduler.h"

#include <algorithm>
#include <cmath>

namespace fuzzy_walker {
namespace core {

StepScheduler::StepScheduler(double rate_hz, Mode mode, double max_step)
    : period_(rate_hz > 0 ? 1.0 / rate_hz : 0.02), max_step_(max_step > 0 ? max_step : 0.1), mode_(mode),
      sample_interval_(0.05 * period_) {}

bool StepScheduler::onSample(double now) {
  // a time that is not finite is no arrival: kept, it would hide every later sample's gap and the watchdog's
  if (!std::isfinite(now)) return false;
  if (have_sample_ && now > last_sample_) {
    const double gap = std::min(now - last_sample_, period_);
    sample_interval_ += 0.05 * (gap - sample_interval_);
  }
  have_sample_ = true;
  last_sample_ = now;
  if (mode_ == Mode::EverySample) return true;
  // a sample this close before the instant counts as on time (the next one would come too late)
  return !have_step_ || now >= next_step_ - early() || now < last_step_;
}

double StepScheduler::early() const { return std::min(0.5 * sample_interval_, 0.25 * period_); }

bool StepScheduler::onTimer(double now) const {
  if (have_step_ && now < last_step_) return true;  // the clock went back: step, and start over
  const bool stopped = !have_sample_ || now - last_sample_ > period_;
  return stopped && (!have_step_ || now - last_step_ >= 0.5 * period_);
}

double StepScheduler::step(double now) {
  if (!std::isfinite(now)) return 0.0;  // no step: the schedule stays, and dt 0 integrates nothing
  double dt = period_;
  if (have_step_ && now >= last_step_) dt = std::min(now - last_step_, max_step_);
  // the next control instant: one period on, or a period from now when the schedule fell behind (a stall)
  if (!have_step_ || now - next_step_ > 0.5 * period_ || now < last_step_) {
    next_step_ = now + period_;
  } else {
    const double instant = next_step_;
    next_step_ += period_;
    if (mode_ == Mode::PerPeriod && have_sample_ && now == last_sample_) {
      // A sample ran this step. The sample that runs a step is the first in [instant - early, instant - early +
      // interval), and one near either end of that window runs it or leaves it to its neighbour by its jitter:
      // steps then come one sample interval early or late, and their commands miss the base's locked send tick.
      // The samples' clock drifts against this one (the sensor's own crystal) and walks them through that end
      // every few minutes, so the instants follow the samples a tenth of the way per step toward the window's
      // middle. The offsets' mean is that middle when the rates are not commensurate, so the rate holds.
      const double middle = 0.5 * sample_interval_ - early();
      const double off = now - instant - middle;
      next_step_ += 0.1 * std::max(-0.5 * sample_interval_, std::min(0.5 * sample_interval_, off));
    }
  }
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
