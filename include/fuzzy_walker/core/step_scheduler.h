#pragma once
// When a periodic stage (a controller, the safety supervisor) steps. ROS-free; times in seconds on one clock the
// caller gives (ROS time, so a simulated clock is followed).
//
// - Per period (the controllers): the input sample nearest each control instant runs the step at once, so a
//   command leaves right after its newest sample instead of waiting up to a period for a timer; the instants
//   advance by one period, so the output keeps the configured rate whatever the input rate (>= it), each
//   pulled a little toward the samples' phase so that no sample sits where its jitter decides the step.
// - Every sample (the supervisor): each input is judged when it arrives.
// In both, a timer is the watchdog: once samples have stopped for a period it steps on every tick, so the output
// keeps its nominal rate (and the stage commands what it commands without input: zero).
#include <cstddef>
#include <vector>

namespace fuzzy_walker {
namespace core {

class StepScheduler {
 public:
  enum class Mode { PerPeriod, EverySample };
  /// rate [Hz] > 0; max_step [s]: the longest dt a step is given (a stall is not integrated whole).
  StepScheduler(double rate_hz, Mode mode, double max_step = 0.1);
  double period() const { return period_; }
  /// A sample arrived at `now`: true if the stage should step now (never for a time that is not finite, which
  /// is ignored).
  bool onSample(double now);
  /// The watchdog timer fired at `now`: true if the stage should step now.
  bool onTimer(double now) const;
  /// A step happens at `now`: returns its dt, the time since the previous step clamped to [0, max_step] (one
  /// period for the first step and after the clock went back; 0, with nothing changed, for a time that is not
  /// finite).
  double step(double now);
  /// Smoothed time between samples [s].
  double sampleInterval() const { return sample_interval_; }

 private:
  double early() const;  // how far before an instant a sample still counts as on time [s]
  double period_, max_step_;
  Mode mode_;
  bool have_sample_{false}, have_step_{false};
  double last_sample_{0}, last_step_{0}, next_step_{0};
  double sample_interval_;
};

/// How long a stage itself did not run: the gaps between its own callbacks beyond `expected_gap` (its watchdog
/// timer's period with a margin), summed. A stage that stalls (the process descheduled on a loaded computer)
/// finds every input old when it resumes, and the first callback to run may be a command or a tick, not the
/// queued samples. The age of an input less the stall since it arrived is how long its source was silent while
/// the stage was looking, which is what a staleness timeout judges. While the stage runs, its watchdog timer
/// keeps the gaps short, so a source that stops is still caught one timeout after its last sample.
class StallClock {
 public:
  /// expected_gap [s] > 0: a gap between callbacks up to this is no stall.
  explicit StallClock(double expected_gap);
  /// A callback runs at `now` [s]: returns the stall total up to now [s], to keep as an input's mark or to
  /// pass to since(). A clock that went back counts no stall.
  double onCallback(double now);
  /// The stall between an input's mark (onCallback's value when it arrived) and the latest callback [s, >= 0].
  double since(double mark) const { return total_ > mark ? total_ - mark : 0.0; }

 private:
  double expected_gap_;
  bool have_{false};
  double last_{0}, total_{0};
};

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
