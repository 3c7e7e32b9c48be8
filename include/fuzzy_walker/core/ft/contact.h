#pragma once
// Is a hand on the handle? Decided on every F/T sample from the whole wrench the sensor gives: the push (forward
// force) and the vertical load (a walker user leans on the handle), combined into one effort
//   e = push + load_weight * min(max(0, load), max_lean)    [N],
// and from how fast that effort falls. A hand letting go shows as a fast fall or a low effort long before a
// push-only deadman could be sure; a gait's oscillating push and load (a few N at about 1 Hz) neither fall that
// fast nor that low. Hysteresis (a doubt threshold below the hold threshold, and a hold time before doubt ends)
// keeps the state from flickering. A load beyond what a lean gives (max_lean) adds nothing: a fall onto the
// handle is no firmer grip (the safety supervisor's overload rule stops the walker for it). ROS-free, explicit time.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace fuzzy_walker {
namespace core {

/// Held: a hand pushes or leans on the handle. Doubtful: the effort fell fast or low, the hand may be leaving:
/// nothing may keep turning or moving on the old intent. Released: doubtful for release_time: no hand.
/// The values are HandleInput's CONTACT_* constants; zero is Released, so a message that never set it is no hand.
enum class Contact : uint8_t { Released = 0, Doubtful = 1, Held = 2 };
const char* contactName(Contact c);

struct ContactParams {
  double load_weight{0.5};   // [-] share of the vertical load that counts as effort
  double max_lean{60.0};     // [N] the most of the vertical load that counts: more is no firmer a grip
  double hold_effort{5.0};   // [N] effort at or above this, for hold_time, is a hand on the handle
  double doubt_effort{3.5};  // [N] effort below this is doubtful at once
  double drop_rate{150.0};   // [N/s] effort falling faster than this is doubtful at once: a fall of more than
  double rate_window{0.02};  // [s]   drop_rate * rate_window (3 N) from its highest within the last rate_window
  double release_time{0.1};  // [s] doubtful for this long: released
  double hold_time{0.1};     // [s] effort >= hold_effort for this long ends a doubt or a release
};
/// Empty when usable (finite, doubt_effort < hold_effort, positive times and rate), else why not.
std::string validate(const ContactParams& p);
/// The launch ceiling of live changes (as the supervisor's, core/safety/supervisor.h): each field of `ceiling`
/// bounds the same field of `p` in the direction that calls a hand held sooner or a release later: from above for
/// load_weight, max_lean, drop_rate, rate_window and release_time, from below for hold_effort, doubt_effort and
/// hold_time. Empty when within it, else the first field past it.
std::string checkCeiling(const ContactParams& p, const ContactParams& ceiling);

class ContactDetector {
 public:
  ContactDetector();
  /// Refuses unusable parameters (the previous ones stay).
  bool configure(const ContactParams& p, std::string* why = nullptr);
  const ContactParams& params() const { return p_; }
  /// One F/T sample at time t [s]: push [N, positive forward], load [N, positive pressing down]. A non-finite
  /// value counts as doubt; time going back (a clock that was set) restarts the fall estimate.
  Contact update(double push, double load, double t);
  Contact state() const { return state_; }
  double effort() const { return effort_; }
  /// Back to Released, with no history (the state a driver starts in: no hand until one is seen).
  void reset();

 private:
  ContactParams p_;
  Contact state_{Contact::Released};
  double effort_{0.0};
  double doubt_since_{0.0}, hold_since_{0.0};
  bool holding_{false};
  struct Sample { double t, e; };
  std::vector<Sample> window_;  // the last rate_window of efforts, oldest first
  double last_t_{0.0};
  bool have_t_{false};
};

}  // namespace core
}  // namespace fuzzy_walker
