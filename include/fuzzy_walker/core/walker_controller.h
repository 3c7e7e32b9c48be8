#pragma once
// One control period of the walker: linear velocity from the push force (admittance L(s)), angular velocity
// from either the fuzzy law (torque + abduction) or the torque admittance A(s). ROS-free, explicit dt, SI units:
// turn rates in rad/s (the fuzzy engine's deg/s are converted once, at its output).
#include <cmath>
#include <string>

#include "fuzzy_walker/core/admittance.h"
#include "fuzzy_walker/core/contact.h"
#include "fuzzy_walker/core/filters.h"
#include "fuzzy_walker/core/fuzzy_engine.h"
#include "fuzzy_walker/core/middle_adaptation.h"

namespace fuzzy_walker {
namespace core {

enum class SteeringLaw { Fuzzy, Admittance };
bool parseSteeringLaw(const std::string& text, SteeringLaw* law);  // "fuzzy" | "admittance"
const char* steeringLawName(SteeringLaw law);

/// Which yaw torque the steering laws read (HandleInput):
/// - Sensor: the torque about the sensor's vertical axis, the paper's input. With one hand it includes the push's
///   lever arm (r x F), an unintended left turn for a right hand that the wrist has to counter;
/// - Grip: the torque the working hand itself applies about its grip (sensor torque minus r x F), so a relaxed
///   hand reads zero whatever it pushes.
enum class TorqueSource { Sensor, Grip };
bool parseTorqueSource(const std::string& text, TorqueSource* source);  // "sensor" | "grip"
const char* torqueSourceName(TorqueSource source);

struct WalkerControllerParams {
  AdmittanceParams linear{2.0, 16.0, 32.0};  // F [N] -> v [m/s]; DC gain 1/32 (m/s)/N
  AdmittanceParams angular{0.75, 6.0, 6.0};  // tau [N m] -> omega [rad/s]; DC gain 1/6 (rad/s)/(N m)
  int torque_window{5};                      // moving average of the torque, in control periods
  double max_linear{0.6};                    // [m/s] forward
  double max_reverse{0.1};                   // [m/s] backward (magnitude)
  double max_angular{M_PI / 2};              // [rad/s] (90 deg/s)
  TorqueSource torque_source{TorqueSource::Sensor};
  MiddleAdaptationParams adaptation;  // of the fuzzy law's Middle abduction centre; off by default
  /// [s] first-order smoothing of the fuzzy law's turn rate; 0, the paper's law, passes it through. The fuzzy
  /// output follows every flicker of the abduction at once, where A(s) gives the torque law inertia.
  double turn_time_constant{0.0};
};
/// Empty when usable, else why not.
std::string validate(const WalkerControllerParams& p);

struct ControlInput {
  bool handle_valid{false};  // F/T sample fresh (a gap up to the nodelet's handle_timeout holds the last one)
  double push_force{0.0};    // [N]
  double yaw_torque{0.0};    // [N m], positive = counter-clockwise
  bool angle_valid{false};   // abduction fresh and valid
  double angle_deg{0.0};     // [deg]
  Contact contact{Contact::Released};  // of the handle sample: anything but Held commands zero
  double grip_torque{0.0};   // [N m] the working hand's own torque about its grip (TorqueSource::Grip)
};

struct ControlOutput {
  double linear{0.0};       // [m/s]
  double angular{0.0};      // [rad/s], positive = left (REP-103)
  double torque_filtered{0.0};  // [N m] the torque_source's torque, averaged over torque_window
  FuzzyEngine::Result fuzzy;  // filled when the fuzzy law ran
  double middle_centre_deg{0.0};  // the Middle abduction centre in force: calibrated + MiddleAdaptation offset
  bool adapting{false};           // the adaptation learnt in this period
  std::string note;           // why the output is zero or limited
};

class WalkerController {
 public:
  /// Refuses inconsistent parameters or FIS (the previous ones stay) and says why.
  bool configure(const WalkerControllerParams& params, const FuzzySystem& fis, std::string* error);
  void setLaw(SteeringLaw law) { law_ = law; }
  SteeringLaw law() const { return law_; }
  const WalkerControllerParams& params() const { return params_; }
  const FuzzyEngine& engine() const { return engine_; }
  const MiddleAdaptation& adaptation() const { return adaptation_; }
  /// The Middle centre back to the calibrated one (explicit; nothing else resets what the adaptation learnt but
  /// switching it off or loading another calibrated centre).
  void resetAdaptation();

  /// One period of dt [s]. A stale or non-finite handle input, or a contact that is not Held, commands zero
  /// and resets the laws (motion resumes from rest, as the safety supervisor's does: a hand that may be leaving
  /// must not keep the last fuzzy turn rate). Under the fuzzy law an invalid angle steers straight (never from
  /// the push-induced torque alone). Outputs are always finite and within the limits.
  ControlOutput step(const ControlInput& in, double dt);
  void reset();
  /// How often step() has reset running laws (stale input or contact lost while they were active): under CPU
  /// load with a hand on the handle this must stay 0.
  unsigned long resets() const { return resets_; }

 private:
  WalkerControllerParams params_;
  Admittance linear_, angular_;
  MovingAverage torque_filter_{5};
  double turn_smoothed_{0.0};  // [rad/s] the fuzzy turn rate after turn_time_constant
  FuzzyEngine engine_;
  MiddleAdaptation adaptation_;
  SteeringLaw law_{SteeringLaw::Fuzzy};
  bool configured_{false};
  bool running_{false};  // the laws hold state from a valid, held input
  unsigned long resets_{0};
};

}  // namespace core
}  // namespace fuzzy_walker
