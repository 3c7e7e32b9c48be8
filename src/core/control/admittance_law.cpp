#include "fuzzy_walker/core/control/admittance_law.h"

namespace fuzzy_walker {
namespace core {

bool AdmittanceLaw::configure(const ParamSource& params, std::string* why) {
  AdmittanceParams p;
  if (!ParamReader(params, why)
           .get("angular_inertia", &p.mass)
           .get("angular_damping", &p.damping)
           .get("angular_stiffness", &p.stiffness)
           .ok())
    return false;
  return configure(p, why);
}

bool AdmittanceLaw::configure(const AdmittanceParams& angular, std::string* why) {
  const std::string bad = validate(angular);
  if (!bad.empty()) {
    if (why) *why = "angular admittance: " + bad;
    return false;
  }
  angular_.setParams(angular);  // keeps the state
  return true;
}

double AdmittanceLaw::turnRate(const SteeringInput& in, double dt, SteeringReport*) {
  return angular_.step(in.torque, dt);
}

FW_REGISTER_STEERING_LAW(AdmittanceLaw, "admittance")

}  // namespace core
}  // namespace fuzzy_walker
