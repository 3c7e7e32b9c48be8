#pragma once
// The last word on the command towards the base: arming, the fault rules and which of them latch, limits and
// rate limiting. ROS-free, explicit time, SI units (turn rates in rad/s; degrees exist only in the cfg,
// converted by the nodelet).
//
// The walker starts disarmed and moves only once a person arms it (arm(), every arming condition holding). A
// latching fault disarms it: it stays stopped after the fault clears, until armed again (IEC 60204-1: a reset
// never restarts motion by itself). Which rule does what (doc/safety.md, "Latching"):
//   re-arm:                 estop, base_fault, ft_stale, ft_unhealthy, overload, bad_command (a second commander
//                           too), a stall longer than max_stall, the F/T stream restarting (its tare lost)
//   resume from rest once   no_hand, contact_doubtful
//   the hand grips again:
//   resume by itself:       vision_degraded
#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include "fuzzy_walker/core/ft/contact.h"

namespace fuzzy_walker {
namespace core {

struct SafetyParams {
  double deadman_force{3.0};          // [N] push below this counts as no hand on the handle
  double deadman_hold{0.3};           // [s] ... for longer than this
  double ft_timeout{0.1};             // [s] handle input older than this is stale (a few periods: a stall is not a fault)
  double vision_timeout{0.2};         // [s] abduction older than this is stale
  double base_timeout{0.3};           // [s] base/healthy older than this counts as unhealthy
  double max_linear{0.6};             // [m/s] forward
  double max_reverse{0.1};            // [m/s] backward (magnitude)
  double max_angular{M_PI / 2};       // [rad/s] (90 deg/s)
  double degraded_max_linear{0.3};    // [m/s] while vision is lost: straight ahead at most this fast
  double linear_accel{0.8};           // [m/s^2] speeding up
  double linear_decel{1.5};           // [m/s^2] ordinary slowing down
  double linear_jerk{8.0};            // [m/s^3] on speeding up
  double angular_accel{M_PI};        // [rad/s^2] (180 deg/s^2)
  double fault_linear_decel{8.0};     // [m/s^2] stopping for a fault: 0.6 m/s to 0 in 75 ms
  double fault_angular_decel{1200.0 * M_PI / 180.0};  // [rad/s^2]: 90 deg/s to 0 in 75 ms
  // Overload: what a hand walking with the walker does not do. Plausible adult values, not measurements: a
  // walking push is 5-30 N and a lean 10-40 N; a stumble shoves the handle, a fall puts much of the body's
  // weight (700 N for 70 kg) on it within a few tenths of a second. Set them per participant.
  double max_push{60.0};              // [N] forward push above this
  double max_load{250.0};             // [N] vertical load above this (about a third of a 75 kg adult's weight)
  double max_load_rate{1000.0};       // [N/s] vertical load rising faster than this (LoadRise)
};
/// Empty when every value is finite and inside its safe range (doc/ros_api.md, Safety.cfg), else why not.
std::string validate(const SafetyParams& p);

/// The launch ceiling: how far live reconfiguration may loosen the limits for this participant, fixed when the
/// supervisor starts (static parameters), so a client on the network cannot raise the speed past what the lab
/// set. Each field of `ceiling` bounds the same field of `p` in its unsafe direction: from above for the
/// speeds, accelerations, jerk, deadman hold, timeouts and overload limits; from below for deadman_force and the
/// decelerations. Empty when `p` is within it, else the first field past it.
std::string checkCeiling(const SafetyParams& p, const SafetyParams& ceiling);

/// In priority order: the first that applies is the one reported.
enum class SafetyRule {
  Ok,
  Unconfigured,  // no valid configuration has been accepted: zero, whatever else holds
  EStop,
  BaseFault,
  FtStale,
  FtUnhealthy,
  Overload,
  BadCommand,
  Disarmed,      // nothing else in force, but not armed (never yet, or a latching fault since): zero
  NoHand,
  ContactDoubtful,
  VisionDegraded
};
const char* safetyRuleName(SafetyRule r);
/// Whether a rule disarms the walker when it fires while armed (the table above).
bool latches(SafetyRule r);

/// How fast the vertical load rises: its rise from the lowest value within `window` [s], per second of the
/// window, on the samples' own stamps. A step of the load counts whole within one window, so a fall onto the
/// handle shows before the load itself passes max_load. ROS-free, explicit time.
class LoadRise {
 public:
  explicit LoadRise(double window = 0.05) : window_(window > 0 ? window : 0.05) {}
  /// One sample [N] at t [s]; returns the rate [N/s, >= 0]. A non-finite sample, or time going back, starts over.
  double update(double load, double t);
  double rate() const { return rate_; }
  void reset() { samples_.clear(); rate_ = 0.0; }

 private:
  struct Sample { double t, load; };
  double window_;
  std::deque<Sample> samples_;
  double rate_{0.0};
};

/// What the supervisor knows at one instant. Times are seconds on one clock; a negative time means never.
struct SafetyInputs {
  double now{0};
  /// [s] >= 0: how long this stage itself did not run since the handle sample arrived (StallClock::since, or a
  /// late timer tick's lateness). The freshness checks excuse it up to one control period; a stall longer than
  /// the supervisor's max stall is itself a fault, which disarms.
  double lateness{0};
  bool estop{false};
  double cmd_linear{0}, cmd_angular{0}, cmd_time{-1};  // [m/s], [rad/s], [s]
  double push_force{0}, handle_time{-1};
  double vertical_load{0};  // [N] + pressing down, from the same F/T sample as push_force
  double load_rate{0};      // [N/s] its rise (LoadRise)
  /// The handle stage holds a host tare taken since the F/T stream (re)started. It turning false while armed is
  /// the stream restarting: the tare is void, which disarms.
  bool tared{false};
  /// The handle's contact state (core/contact.h), from the same F/T sample as push_force. Released is no hand;
  /// Doubtful stops turning at once and motion through the fault deceleration, and ends when the hand is back.
  Contact contact{Contact::Released};
  bool ft_healthy{false};
  double ft_healthy_time{-1};
  bool vision_valid{false};
  double vision_time{-1};
  bool base_healthy{false};
  double base_time{-1};
  bool require_base{true};  // false when no base reports health (bench tests without a base)
  /// Publishers on the command topic. More than one is a bad command: two commanders interleave (and double the
  /// rate) and nobody knows which one is driving (diff_drive_controller's allow_multiple_cmd_vel_publishers).
  int commanders{1};
};

/// What arming needs beyond SafetyInputs, found by the nodelet at the moment of the request: each false one is
/// named in the answer with its detail.
struct ArmRequest {
  bool base_link_ok{false};  // base/interface is the one the launch names
  std::string base_link;     // e.g. "socketcan:can0 (expected socketcan:can0)"
  bool side_ok{false};       // the working side in force is the profile's
  std::string side;          // e.g. "right (profile right, handle stage right, abduction right)"
};

/// One condition of arming, as the answer and preflight report it.
struct ArmCondition {
  std::string name;  // e.g. "tared"
  bool ok{false};
  std::string detail;  // what was found, and on a failure what to do
};

struct SafetyOutput {
  double linear{0}, angular{0};  // [m/s], [rad/s]
  SafetyRule rule{SafetyRule::Ok};
  std::string reason;
  bool degraded{false};
  bool armed{false};
  /// While disarmed: the latching fault that disarmed it ("" when never armed, or disarmed on request).
  std::string latched;
};

class SafetySupervisor {
 public:
  /// period [s] > 0: the control period, the part of a stall the freshness checks excuse (a tick that ran before
  /// the samples queued behind it). max_stall [s] >= period: the longest stall of this stage that is not a fault;
  /// a longer one disarms. Not finite or out of order: 20 ms and 100 ms (50 Hz, and the F/T timeout, which the
  /// base driver's own command watchdog also keeps).
  explicit SafetySupervisor(double period = kDefaultPeriod, double max_stall = kDefaultMaxStall);
  static constexpr double kDefaultPeriod = 0.02;
  static constexpr double kDefaultMaxStall = 0.1;
  /// Refuses parameters outside their safe ranges (the previous ones stay). Until a set is accepted every step
  /// commands zero (SafetyRule::Unconfigured).
  bool configure(const SafetyParams& p, std::string* error);
  bool configured() const { return configured_; }
  const SafetyParams& params() const { return p_; }
  double period() const { return period_; }
  double maxStall() const { return max_stall_; }

  /// Each arming condition at `in.now`: configured, no e-stop, the F/T stream healthy and fresh, a host tare since
  /// it started, the handle released, the base ready on the interface the launch names, the working side, a fresh
  /// command from one commander, no overload.
  std::vector<ArmCondition> armingConditions(const SafetyInputs& in, const ArmRequest& request) const;
  /// Arms when every condition holds (motion may then start, from rest); otherwise stays disarmed. *answer: "armed",
  /// or each condition that fails with its detail.
  bool arm(const SafetyInputs& in, const ArmRequest& request, std::string* answer);
  /// Disarms at once (zero through the fault deceleration), for `why` (an operator's request, a tool).
  void disarm(const std::string& why);
  bool armed() const { return armed_; }

  /// One control period of dt [s]. Faults command zero through the fault deceleration, the e-stop at once, a
  /// doubtful contact the turn rate at once (a user who lets go mid-turn must not keep being turned);
  /// vision loss drives straight at reduced speed; NaN/Inf commands become zero. A latching fault disarms.
  /// After any stop, motion resumes from the current (zero) output under the ordinary acceleration and jerk
  /// limits.
  SafetyOutput step(const SafetyInputs& in, double dt);
  void reset();

 private:
  SafetyParams p_;
  double period_;
  double max_stall_;
  double v_{0}, a_{0}, w_{0};  // limiter state: output speed, its rate, turn rate
  double hand_absent_since_{-1};
  bool configured_{false};
  bool armed_{false};
  std::string disarmed_by_;   // the latching rule and reason, or the operator's why
  bool latched_by_fault_{false};
};

}  // namespace core
}  // namespace fuzzy_walker
