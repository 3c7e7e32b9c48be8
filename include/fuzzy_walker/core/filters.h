#pragma once
// Input filters with O(1) work per sample. Non-finite samples are ignored (the output holds).
#include <cstddef>
#include <vector>

namespace fuzzy_walker {
namespace core {

/// Moving average over the last `window` finite samples (the paper smooths 50 Hz data with 60 samples).
/// Uses a ring buffer and a compensated running sum, so each add is O(1) and the sum does not drift.
class MovingAverage {
 public:
  explicit MovingAverage(std::size_t window = 60);
  /// Changes the window (>= 1; 0 is treated as 1) and resets.
  void setWindow(std::size_t window);
  std::size_t window() const { return buffer_.size(); }
  /// Adds a sample; returns false (and changes nothing) if it is NaN or Inf.
  bool add(double sample);
  /// Mean of the samples held; 0 when empty (check valid()).
  double value() const;
  bool valid() const { return count_ > 0; }
  std::size_t count() const { return count_; }
  void reset();

 private:
  void accumulate(double x);
  std::vector<double> buffer_;
  std::size_t head_{0};
  std::size_t count_{0};
  double sum_{0.0};
  double compensation_{0.0};
};

/// First-order low-pass y += a (x - y), a = 1 - exp(-2 pi fc dt), exact for a sample held over dt.
class LowPass {
 public:
  explicit LowPass(double cutoff_hz = 5.0);
  /// Cutoff in Hz; non-finite or <= 0 is rejected (returns false, keeps the old cutoff).
  bool setCutoff(double cutoff_hz);
  double cutoff() const { return cutoff_hz_; }
  /// Filters `sample` held for `dt` seconds. The first finite sample initialises the output.
  /// A non-finite sample or a dt that is non-finite or <= 0 leaves the output unchanged.
  double update(double sample, double dt);
  double value() const { return y_; }
  bool valid() const { return initialised_; }
  void reset();

 private:
  double cutoff_hz_;
  double y_{0.0};
  bool initialised_{false};
};

}  // namespace core
}  // namespace fuzzy_walker
