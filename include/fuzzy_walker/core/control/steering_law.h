#pragma once
// The steering-law contract: how a walker controller turns the handle and posture inputs of one control period
// into a turn rate. The controller around it (walker_controller.h) owns what every law shares: the push -> speed
// admittance, the torque input and its filter, the limits, and stopping when the hand is off. A new law is one
// class implementing SteeringLaw plus one FW_REGISTER_STEERING_LAW line in its .cpp (admittance_law.cpp is the
// smallest example); the controllers then accept its name as their `controller` parameter, and it reads its own
// parameters from the controller's configuration (param_source.h). ROS-free; SI units, turn rates in rad/s.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fuzzy_walker/core/body/abduction.h"
#include "fuzzy_walker/core/control/fuzzy_engine.h"
#include "fuzzy_walker/core/control/param_source.h"

namespace fuzzy_walker {
namespace core {

/// What a law sees in one period (the hand is on the handle and the handle input fresh: otherwise the law does
/// not run, and is reset).
struct SteeringInput {
  double torque{0.0};      // [N m] the torque source's yaw torque averaged over the torque window, + counter-clockwise
  double push_force{0.0};  // [N] forward
  bool angle_valid{false};  // the working arm's shoulder abduction is fresh and valid
  double angle_deg{0.0};    // [deg] that abduction
  double turn_limit{0.0};   // [rad/s] the controller's |turn rate| limit (what will be commanded at most)
};

/// What a law did, for controller/state and the diagnostics (a law without a part leaves it at its default).
struct SteeringReport {
  FuzzyEngine::Result fuzzy;     // the fuzzy inference of this period
  double middle_centre_deg{0.0};  // the Middle abduction centre in force (calibrated + adaptation)
  double middle_offset_deg{0.0};  // what the adaptation has moved it [deg]
  bool adaptation{false};         // the adaptation is on
  bool adapting{false};           // it learnt in this period
  std::string note;               // why the law turned less than it could (e.g. "abduction invalid: straight only")
};

/// Which arm works, for laws whose rules depend on it (the fuzzy law's table is mirrored for a left arm).
struct SteeringContext {
  Side side{Side::Right};
};

class SteeringLaw {
 public:
  virtual ~SteeringLaw() = default;
  /// The registered name (the controllers' `controller` value).
  virtual const char* name() const = 0;
  /// Reads this law's parameters from `params`; false, with the reason, when one is missing or the set is
  /// unusable: the law then keeps its previous parameters and state. A usable set keeps the law's state
  /// (retuning while walking must not jolt the walker) unless the law says otherwise.
  virtual bool configure(const ParamSource& params, std::string* why) = 0;
  /// One period of dt [s] > 0: the turn rate [rad/s, + left, REP-103], finite. The controller clamps it to
  /// in.turn_limit.
  virtual double turnRate(const SteeringInput& in, double dt, SteeringReport* report) = 0;
  /// Back to rest: no memory of the previous turn (the hand left the handle, the input went stale, the law was
  /// switched in). What a law learns across a session (the Middle adaptation) is not rest state and stays.
  virtual void reset() = 0;
  /// What the law has learnt about this participant back to the calibration (a new session); says what was
  /// undone. Default: nothing learnt.
  virtual std::string resetLearning() { return std::string(); }
  /// The standing part of the report, filled every period even when the law does not run (no hand).
  virtual void describe(SteeringReport* /*report*/) const {}
};

using SteeringLawFactory = std::function<std::unique_ptr<SteeringLaw>(const SteeringContext&)>;

/// The registry of laws, filled by FW_REGISTER_STEERING_LAW at load time. False for a name taken already.
bool registerSteeringLaw(const std::string& name, SteeringLawFactory factory);
/// A new, unconfigured law; nullptr for a name nobody registered.
std::unique_ptr<SteeringLaw> makeSteeringLaw(const std::string& name, const SteeringContext& context);
/// Every registered name, sorted.
std::vector<std::string> steeringLawNames();

}  // namespace core
}  // namespace fuzzy_walker

/// In a law's .cpp, inside namespace fuzzy_walker::core: registers Class (constructible from a SteeringContext) as `name`.
#define FW_REGISTER_STEERING_LAW(Class, name)                                                            \
  namespace {                                                                                           \
  const bool fw_steering_law_registered_##Class = ::fuzzy_walker::core::registerSteeringLaw(           \
      name, [](const ::fuzzy_walker::core::SteeringContext& c) -> std::unique_ptr<::fuzzy_walker::core::SteeringLaw> { \
        return std::unique_ptr<::fuzzy_walker::core::SteeringLaw>(new Class(c));                      \
      });                                                                                               \
  }
