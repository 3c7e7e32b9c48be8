#pragma once
// The conventional steering law (the paper's baseline, after Sierra et al.): the turn rate from the handle torque
// through the mass-damper-spring admittance A(s) = (1/J) / (s^2 + (b_a/J) s + k_a/J). The torque alone steers,
// so with one hand on the handle the push's lever arm turns the walker unless the wrist counters it.
#include "fuzzy_walker/core/control/admittance.h"
#include "fuzzy_walker/core/control/steering_law.h"

namespace fuzzy_walker {
namespace core {

class AdmittanceLaw : public SteeringLaw {
 public:
  explicit AdmittanceLaw(const SteeringContext& = SteeringContext()) {}
  const char* name() const override { return "admittance"; }
  /// Keys angular_inertia [N m s^3/rad], angular_damping [N m s^2/rad], angular_stiffness [N m s/rad], all > 0.
  bool configure(const ParamSource& params, std::string* why) override;
  bool configure(const AdmittanceParams& angular, std::string* why);
  double turnRate(const SteeringInput& in, double dt, SteeringReport* report) override;
  void reset() override { angular_.reset(); }
  const AdmittanceParams& params() const { return angular_.params(); }

 private:
  Admittance angular_{AdmittanceParams{0.75, 6.0, 6.0}};  // DC gain 1/6 (rad/s)/(N m)
};

}  // namespace core
}  // namespace fuzzy_walker
