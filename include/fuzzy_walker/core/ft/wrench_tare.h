#pragma once
// Host-side tare of a 6-axis wrench (Fx Fy Fz [N], Tx Ty Tz [N m]): the bias is the mean of the latest
// readings, taken when asked (nobody touching the handle), and subtracted from every reading after that.
// ROS-free. Not thread-safe by itself: an owner that reads and tares from two threads locks around it.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace fuzzy_walker {
namespace core {

using Wrench6 = std::array<double, 6>;

/// What a tare accepts: the samples' spread (standard deviation per axis) and the bias's size. A hand resting on
/// the handle shows as a spread (tremor) or a bias (its push and lean); a tare taken with one would make the hand's
/// load the zero, and its letting go a push backwards. A limit of 0 is no limit.
struct TareLimits {
  double max_force_sd{0.0};   // [N] per force axis
  double max_torque_sd{0.0};  // [N m] per torque axis
  double max_force{0.0};      // [N] |bias force|
  double max_torque{0.0};     // [N m] |bias torque|
};
/// Empty when usable (finite, >= 0), else why not.
std::string validate(const TareLimits& l);

class WrenchTare {
 public:
  /// `samples` (>= 1; 0 counts as 1): how many of the latest readings a tare averages.
  explicit WrenchTare(std::size_t samples = 100);
  void setSamples(std::size_t samples);
  std::size_t samples() const { return ring_.size(); }
  /// Keeps `raw` for the next tare and writes raw - bias to *tared. False, keeping nothing, when a component is
  /// NaN or Inf (*tared untouched).
  bool apply(const Wrench6& raw, Wrench6* tared);
  /// bias := mean of the latest samples() readings. False, with the reason in *why and the bias unchanged, while
  /// fewer were kept, or when their spread or their mean is beyond `limits`.
  bool tare(std::string* why = nullptr, const TareLimits& limits = TareLimits());
  /// The spread (sd per axis) of the samples the last tare() looked at, accepted or not.
  const Wrench6& spread() const { return spread_; }
  void clearBias() { bias_.fill(0.0); }
  const Wrench6& bias() const { return bias_; }
  std::size_t kept() const { return count_; }

 private:
  std::vector<Wrench6> ring_;
  std::size_t head_{0}, count_{0};
  Wrench6 bias_{};
  Wrench6 spread_{};
};

}  // namespace core
}  // namespace fuzzy_walker
