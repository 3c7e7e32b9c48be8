#pragma once
// When a base driver's periodic send tick fires: locked to the phase of the commands it carries. ROS-free; times
// in seconds on the tick's own clock.
#include <cstddef>
#include <vector>

namespace fuzzy_walker {
namespace core {

/// The phase of a periodic send tick (ranger_base's 0x111 stream), locked to the commands it carries. The
/// controllers' control instants advance by one period, so their commands arrive on a grid of their own;
/// a free-running tick of the same rate writes each one 0-period later at random (10 ms on average at 50 Hz).
/// Locked, each frame goes out a delay after the expected arrival of a command: the command is a small, steady
/// time old at its frame. The phase is pulled in at most `max_slew` of a period per frame, so the stream stays
/// steady (every interval within period * (1 +- max_slew)) while it locks, and when the commands' phase moves.
/// A command later than the delay waits one period for the next frame, which then carries a command a period
/// older, so the delay has to cover the arrivals' jitter, and that jitter is the computer's (a loaded one delays
/// some commands by milliseconds, an idle one by tens of microseconds). With `max_delay` > `delay` the delay
/// adapts to it: `delay` after the latest arrival, relative to the grid, among the last `window` commands, and
/// at most `max_delay`; with `max_delay` <= `delay` it is `delay`, fixed. Times in seconds on the tick's clock.
class SendPhase {
 public:
  /// period [s] > 0; delay [s] in [0, period / 2); max_slew in (0, 0.5]; relock_after [s]: a gap in the commands
  /// this long starts the grid over from the next one; max_delay [s] < period / 2 (<= delay: a fixed delay);
  /// window: how many commands' lateness the adaptive delay looks back on (>= 1). Out-of-range values fall back
  /// to a free-running tick.
  SendPhase(double period, double delay, double max_slew = 0.1, double relock_after = 0.5, double max_delay = 0.0,
            int window = 250);
  /// A new command arrived at `now`.
  void onCommand(double now);
  /// A frame was sent at `now`: when the next one is due (now + period, corrected toward the locked phase).
  double next(double now) const;
  bool locked() const { return locked_; }
  /// The expected arrival of the latest command, on its grid [s] (meaningful while locked).
  double arrival() const { return arrival_; }
  /// How long after the expected arrival the frames go out now [s].
  double delay() const { return delay_; }

 private:
  double period_, min_delay_, max_delay_, max_slew_, relock_after_;
  bool enabled_, locked_{false};
  double arrival_{0}, last_command_{0};
  double delay_;
  std::vector<double> lateness_;  // ring of the latest commands' lateness against the grid [s]
  std::size_t next_slot_{0};
};

}  // namespace core
}  // namespace fuzzy_walker
