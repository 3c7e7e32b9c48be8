#include "fuzzy_walker/core/filters.h"

#include <cmath>

namespace fuzzy_walker {
namespace core {

MovingAverage::MovingAverage(std::size_t window) { setWindow(window); }

void MovingAverage::setWindow(std::size_t window) {
  buffer_.assign(window == 0 ? 1 : window, 0.0);
  reset();
}

void MovingAverage::reset() {
  head_ = 0;
  count_ = 0;
  sum_ = 0.0;
  compensation_ = 0.0;
}

// Kahan-Babuska summation: adding and removing samples for hours must not leave a residue in the sum.
void MovingAverage::accumulate(double x) {
  const double t = sum_ + x;
  if (std::fabs(sum_) >= std::fabs(x))
    compensation_ += (sum_ - t) + x;
  else
    compensation_ += (x - t) + sum_;
  sum_ = t;
}

bool MovingAverage::add(double sample) {
  if (!std::isfinite(sample)) return false;
  if (count_ == buffer_.size()) accumulate(-buffer_[head_]);
  else ++count_;
  buffer_[head_] = sample;
  accumulate(sample);
  head_ = (head_ + 1) % buffer_.size();
  return true;
}

double MovingAverage::value() const {
  return count_ == 0 ? 0.0 : (sum_ + compensation_) / static_cast<double>(count_);
}

LowPass::LowPass(double cutoff_hz) : cutoff_hz_(5.0) { setCutoff(cutoff_hz); }

bool LowPass::setCutoff(double cutoff_hz) {
  if (!std::isfinite(cutoff_hz) || cutoff_hz <= 0.0) return false;
  cutoff_hz_ = cutoff_hz;
  return true;
}

double LowPass::update(double sample, double dt) {
  if (!std::isfinite(sample) || !std::isfinite(dt) || dt <= 0.0) return y_;
  if (!initialised_) {
    y_ = sample;
    initialised_ = true;
    return y_;
  }
  const double a = 1.0 - std::exp(-2.0 * M_PI * cutoff_hz_ * dt);
  y_ += a * (sample - y_);
  return y_;
}

void LowPass::reset() {
  y_ = 0.0;
  initialised_ = false;
}

}  // namespace core
}  // namespace fuzzy_walker
