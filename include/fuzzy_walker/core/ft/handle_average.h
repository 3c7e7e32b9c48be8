#pragma once
// Anti-aliasing decimation of the handle quantities, so ft/handle can go out at a rate of its own below the
// sensor's (HandleStage ~handle_rate). The controllers step at 50 Hz on the newest ft/handle sample: fed every
// sample of a 1-8 kHz stream they point-sample it, and whatever the handle carries above 25 Hz (the frame's and
// the wheels' vibration, the sensor's noise) aliases into the steering band. Fed the mean of the samples since
// the previous output, they see a boxcar-filtered signal instead, at a fraction of the messages. ROS-free.
#include <cstddef>

#include "fuzzy_walker/core/ft/handle.h"

namespace fuzzy_walker {
namespace core {

/// The mean of every handle sample added since the last take(). The contact is the most cautious one among them
/// (Released before Doubtful before Held), so a release inside the window is never averaged away.
class HandleAverager {
 public:
  void add(const HandleSample& s);
  std::size_t count() const { return n_; }
  /// The mean of the samples since the last take() into *out, and a new window; false, changing nothing, when
  /// there were none.
  bool take(HandleSample* out);

 private:
  double push_{0}, load_{0}, yaw_{0}, grip_{0}, effort_{0};
  Contact contact_{Contact::Held};
  std::size_t n_{0};
};

/// When a decimated output is due, judged on the samples' own stamps [s] (the sensor's sample clock), so the
/// output keeps its spacing however the samples arrive: once per 1/rate, and at every sample for rate 0.
class OutputGate {
 public:
  /// rate [Hz] >= 0; false, keeping the rate in force, for a negative or non-finite one.
  bool configure(double rate_hz);
  double rate() const { return period_ > 0 ? 1.0 / period_ : 0.0; }
  /// Whether the sample stamped t closes the current window. The first sample does; a stamp that goes back, or
  /// one more than a period past the due time (a gap in the stream), restarts the schedule from itself.
  bool due(double t);
  /// The stamp [s] at or after which the next sample closes the window; NaN before the first sample and at rate 0
  /// (every sample closes one).
  double nextDue() const;

 private:
  double period_{0}, next_{0};
  bool started_{false};
};

/// How long [s] a receive thread may sleep, now [s], before it reads its socket again, so that it wakes once per
/// output window instead of once per datagram and still reads the sample that closes the window as soon as it
/// arrives: until `margin` before next_due (OutputGate::nextDue, on the same clock as now), at most max_sleep.
/// 0 (do not sleep) when next_due is not finite, when less than a millisecond would be slept, or for absurd
/// arguments. The samples in between wait in the socket and are read together; their mean is the same.
double coalesceSleep(double next_due, double now, double margin, double max_sleep);

}  // namespace core
}  // namespace fuzzy_walker
