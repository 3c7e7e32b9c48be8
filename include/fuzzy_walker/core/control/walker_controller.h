#pragma once
// One control period of the walker: the linear velocity from the push force through the admittance L(s), the
// turn rate from the steering law in force (steering_law.h: the fuzzy law, the admittance law A(s), ...), both
// limited, and zero whenever the hand is not on the handle. ROS-free, explicit dt, SI units (rad/s).
#include <cmath>
#include <memory>
#include <string>

#include "fuzzy_walker/core/control/admittance.h"
#include "fuzzy_walker/core/control/steering_law.h"
#include "fuzzy_walker/core/filters.h"
#include "fuzzy_walker/core/ft/contact.h"

namespace fuzzy_walker {
namespace core {

/// Which yaw torque the steering laws read (HandleInput):
/// - Sensor: the torque about the sensor's vertical axis, the paper's input. With one hand it includes the push's
///   lever arm (r x F), an unintended left turn for a right hand that the wrist has to counter;
/// - Grip: the torque the working hand itself applies about its grip (sensor torque minus r x F), so a relaxed
///   hand reads zero whatever it pushes.
enum class TorqueSource { Sensor, Grip };
bool parseTorqueSource(const std::string& text, TorqueSource* source);  // "sensor" | "grip"
const char* torqueSourceName(TorqueSource source);

/// What every law shares. The cfg keys (param_source.h): linear_mass, linear_damping, linear_stiffness,
/// torque_window, max_linear, max_reverse, max_angular_dps [deg/s], torque_source.
struct WalkerControllerParams {
  AdmittanceParams linear{2.0, 16.0, 32.0};  // F [N] -> v [m/s]; DC gain 1/32 (m/s)/N
  int torque_window{5};                      // moving average of the torque, in control periods
  double max_linear{0.6};                    // [m/s] forward
  double max_reverse{0.1};                   // [m/s] backward (magnitude)
  double max_angular{M_PI / 2};              // [rad/s] (90 deg/s)
  TorqueSource torque_source{TorqueSource::Sensor};
};
/// Empty when usable, else why not.
std::string validate(const WalkerControllerParams& p);
/// From the controller's configuration (the keys above); false with the first missing or unusable one.
bool readWalkerControllerParams(const ParamSource& source, WalkerControllerParams* p, std::string* why);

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
  double linear{0.0};           // [m/s]
  double angular{0.0};          // [rad/s], positive = left (REP-103)
  double torque_filtered{0.0};  // [N m] the torque_source's torque, averaged over torque_window
  SteeringReport steering;      // what the law in force did
  std::string note;             // why the output is zero or limited
};

class WalkerController {
 public:
  /// Refuses unusable parameters (the previous ones stay) and says why.
  bool configure(const WalkerControllerParams& params, std::string* error);
  bool configured() const { return configured_; }
  /// The steering law in force (shared: the nodelet keeps the laws it has made, to switch back and forth). A
  /// different law starts from rest, and so does the speed. nullptr: no law, so no turning.
  void setLaw(std::shared_ptr<SteeringLaw> law);
  const std::shared_ptr<SteeringLaw>& law() const { return law_; }
  const WalkerControllerParams& params() const { return params_; }

  /// One period of dt [s]. A stale or non-finite handle input, or a contact that is not Held, commands zero
  /// and resets the law and the admittance (motion resumes from rest, as the safety supervisor's does: a hand
  /// that may be leaving must not keep the last turn rate). Outputs are always finite and within the limits.
  ControlOutput step(const ControlInput& in, double dt);
  void reset();
  /// How often step() has reset running laws (stale input or contact lost while they were active): under CPU
  /// load with a hand on the handle this must stay 0.
  unsigned long resets() const { return resets_; }

 private:
  WalkerControllerParams params_;
  Admittance linear_;
  MovingAverage torque_filter_{5};
  std::shared_ptr<SteeringLaw> law_;
  bool configured_{false};
  bool running_{false};  // the laws hold state from a valid, held input
  unsigned long resets_{0};
};

}  // namespace core
}  // namespace fuzzy_walker
