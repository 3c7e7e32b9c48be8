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

}  // namespace core
}  // namespace fuzzy_walker
