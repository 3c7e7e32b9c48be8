#pragma once
// From the raw wrench of the F/T sensor under the handles to what the controllers and the safety supervisor use,
// one sample at a time: the tare, the rotation into the walker frame, the push, the vertical load, the yaw torque
// the sensor sees, the torque the working hand itself applies at its grip, and the contact state. ROS-free;
// HandleStage (and the F/T driver's thread) run one of these per sample.
#include <Eigen/Core>
#include <string>

#include "fuzzy_walker/core/ft/contact.h"
#include "fuzzy_walker/core/ft/wrench_tare.h"

namespace fuzzy_walker {
namespace core {

struct HandleGeometry {
  /// Rotation from the sensor frame into the walker frame (base_link).
  Eigen::Matrix3d rotation{Eigen::Matrix3d::Identity()};
  /// The working hand's grip point in the sensor frame [m]: the push acts there, so its lever arm r adds r x F
  /// to the torque the sensor measures.
  Eigen::Vector3d grip{Eigen::Vector3d::Zero()};
  /// Which walker-frame axis carries the push (0 x, 1 y, 2 z) and with which sign: the paper reads the sensor's
  /// own axes; a mount that is not axis-aligned is handled by `rotation`.
  int force_axis{0};
  double force_sign{1.0};
  int torque_axis{2};  // the steering torque's axis (z: about the vertical)
  double torque_sign{1.0};
};
/// Empty when usable (finite, a proper rotation, axes 0..2, signs +-1), else why not.
std::string validate(const HandleGeometry& g);

struct HandleSample {
  double push{0};          // [N] along the walker's forward axis, positive = pushing forward
  double vertical_load{0}; // [N] downward, positive = leaning on the handle
  double yaw_torque{0};    // [N m] about the vertical, positive counter-clockwise: what the sensor measures
  double grip_torque{0};   // [N m] the same axis, about the grip: the torque the hand itself applies (wrist)
  double effort{0};        // [N] what the contact is decided on
  Contact contact{Contact::Released};
};

class HandleModel {
 public:
  bool configure(const HandleGeometry& g, std::string* why = nullptr);
  const HandleGeometry& geometry() const { return g_; }
  WrenchTare& tare() { return tare_; }
  ContactDetector& contact() { return contact_; }
  /// One raw sample (sensor frame) at time t [s]: *tared gets it minus the tare bias (sensor frame) and *out the
  /// handle quantities. False, changing nothing but the contact (which turns doubtful), for a non-finite sample.
  bool update(const Wrench6& raw, double t, Wrench6* tared, HandleSample* out);

 private:
  HandleGeometry g_;
  WrenchTare tare_;
  ContactDetector contact_;
};

}  // namespace core
}  // namespace fuzzy_walker
