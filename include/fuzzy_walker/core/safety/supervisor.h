#pragma once
// The last word on the command towards the base: fault rules, limits and rate limiting. ROS-free, explicit time,
// SI units (turn rates in rad/s; degrees exist only in the cfg, converted by the nodelet).
#include <cmath>
#include <string>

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
};
/// Empty when every value is finite and inside its safe range (README, "Safety supervisor"), else why not.
std::string validate(const SafetyParams& p);

/// The launch ceiling: how far live reconfiguration may loosen the limits for this participant, fixed when the
/// supervisor starts (static parameters), so a client on the network cannot raise the speed past what the lab
/// set. Each field of `ceiling` bounds the same field of `p` in its unsafe direction: from above for the
/// speeds, accelerations, jerk, deadman hold and timeouts; from below for deadman_force and the decelerations.
/// Empty when `p` is within it, else the first field past it.
std::string checkCeiling(const SafetyParams& p, const SafetyParams& ceiling);

/// In priority order: the first that applies is the one reported.
enum class SafetyRule {
  Ok,
  Unconfigured,  // no valid configuration has been accepted: zero, whatever else holds
  EStop,
  BaseFault,
  FtStale,
  FtUnhealthy,
  NoHand,
  ContactDoubtful,
  BadCommand,
  VisionDegraded
};
const char* safetyRuleName(SafetyRule r);

/// What the supervisor knows at one instant. Times are seconds on one clock; a negative time means never.
struct SafetyInputs {
  double now{0};
  /// [s] >= 0: how long this stage itself did not run since the handle sample arrived (StallClock::since, or a
  /// late timer tick's lateness). The time this process was not scheduled (a stall of the machine) is not an
  /// input's fault, so the freshness checks do not count it in an input's age.
  double lateness{0};
  bool estop{false};
  double cmd_linear{0}, cmd_angular{0}, cmd_time{-1};  // [m/s], [rad/s], [s]
  double push_force{0}, handle_time{-1};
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

struct SafetyOutput {
  double linear{0}, angular{0};  // [m/s], [rad/s]
  SafetyRule rule{SafetyRule::Ok};
  std::string reason;
  bool degraded{false};
};

class SafetySupervisor {
 public:
  /// Refuses parameters outside their safe ranges (the previous ones stay). Until a set is accepted every step
  /// commands zero (SafetyRule::Unconfigured).
  bool configure(const SafetyParams& p, std::string* error);
  bool configured() const { return configured_; }
  const SafetyParams& params() const { return p_; }
  /// One control period of dt [s]. Faults command zero through the fault deceleration, the e-stop at once, a
  /// doubtful contact the turn rate at once (a user who lets go mid-turn must not keep being turned);
  /// vision loss drives straight at reduced speed; NaN/Inf commands become zero. After any stop, motion
  /// resumes from the current (zero) output under the ordinary acceleration and jerk limits.
  SafetyOutput step(const SafetyInputs& in, double dt);
  void reset();

 private:
  SafetyParams p_;
  double v_{0}, a_{0}, w_{0};  // limiter state: output speed, its rate, turn rate
  double hand_absent_since_{-1};
  bool configured_{false};
};

}  // namespace core
}  // namespace fuzzy_walker
