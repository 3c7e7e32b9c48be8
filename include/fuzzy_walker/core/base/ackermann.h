#pragma once
// Twist <-> Double-Ackermann command for the Ranger Mini V3 (both axles steer, mirror-symmetric).
#include "fuzzy_walker/core/base/ranger_protocol.h"

namespace fuzzy_walker {
namespace core {

struct AckermannGeometry {
  double wheelbase{0.494};        // L [m]
  double track{0.364};            // W [m]
  double max_inner_angle{0.6981}; // [rad], 40 deg
  double max_spin_rate{4.8};      // [rad/s]
  /// Smallest turn radius at the base centre [m]: L / (2 tan(max_inner_angle)) + W / 2 (0.4764 m).
  double minTurnRadius() const;
  /// Distance from the centre to a wheel [m]: a spin turns each wheel on this radius.
  double spinRadius() const;
};

/// What to do with a turn-on-the-spot request (omega != 0 at v = 0).
enum class SpotTurnPolicy {
  Hold,  ///< command zero: a person walking behind the walker must not be swung round (default)
  Spin   ///< spin mode about the centre at the requested rate
};
/// Where the spin rate goes in 0x111: bytes 2-3 as rad/s (ugv_sdk, V3 ROS driver) or bytes 4-5 as the wheel
/// speed omega * spin radius (ugv_sdk PR #10, Ranger Mini V2 firmware). Unverified for V3, hence a parameter.
enum class SpinBytes { AngularField, LateralField };

struct AckermannCommand {
  uint8_t mode{ranger::MODE_DUAL_ACKERMANN};
  MotionCommand frame;       // what goes into 0x111
  double achieved_omega{0};  // [rad/s] the turn rate this command really produces
  bool turn_limited{false};  // the requested turn was tighter than the minimum radius
  bool held{false};          // a spot turn was refused (SpotTurnPolicy::Hold)
};

/// v [m/s], omega [rad/s] (REP-103, positive CCW). |v| below 1 mm/s counts as 0. Non-finite input gives a zero
/// command. Never produces NaN (unlike R = v/omega at v = omega = 0 in the public driver).
AckermannCommand toDoubleAckermann(double v, double omega, const AckermannGeometry& g, SpotTurnPolicy policy,
                                   SpinBytes spin_bytes = SpinBytes::AngularField);

/// Turn rate of the base from feedback speed v [m/s] and inner-wheel angle [rad] in Double-Ackermann mode.
double ackermannYawRate(double v, double inner_angle, const AckermannGeometry& g);

/// Planar odometry integrated with an explicit dt.
struct Odometry2D {
  double x{0}, y{0}, yaw{0};  // [m], [m], [rad]
  double v{0}, omega{0};      // [m/s], [rad/s]
  /// Advances by dt [s] with the base's feedback. Non-finite values or dt <= 0 leave the pose unchanged.
  void update(const MotionState& fb, uint8_t motion_mode, double dt, const AckermannGeometry& g);
};

}  // namespace core
}  // namespace fuzzy_walker
