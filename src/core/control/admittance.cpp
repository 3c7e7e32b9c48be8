#include "fuzzy_walker/core/control/admittance.h"

#include <cmath>
#include <sstream>
#include <unsupported/Eigen/MatrixFunctions>

namespace fuzzy_walker {
namespace core {

std::string validate(const AdmittanceParams& p) {
  std::ostringstream why;
  if (!std::isfinite(p.mass) || p.mass <= 0.0) why << "mass must be finite and > 0 (got " << p.mass << ")";
  else if (!std::isfinite(p.damping) || p.damping <= 0.0) why << "damping must be finite and > 0 (got " << p.damping << ")";
  else if (!std::isfinite(p.stiffness) || p.stiffness <= 0.0) why << "stiffness must be finite and > 0 (got " << p.stiffness << ")";
  return why.str();
}

Admittance::Admittance(const AdmittanceParams& p) {
  if (!setParams(p)) setParams(AdmittanceParams());
}

bool Admittance::setParams(const AdmittanceParams& p) {
  if (!validate(p).empty()) return false;
  params_ = p;
  cached_dt_ = -1.0;
  return true;
}

void Admittance::setState(double y, double dydt) {
  if (std::isfinite(y) && std::isfinite(dydt)) x_ << y, dydt;
}

// exp([[A, B], [0, 0]] dt) = [[Ad, Bd], [0, 1]] gives the exact zero-order-hold step.
void Admittance::discretise(double dt) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m(0, 1) = 1.0;
  m(1, 0) = -params_.stiffness / params_.mass;
  m(1, 1) = -params_.damping / params_.mass;
  m(1, 2) = 1.0 / params_.mass;
  const Eigen::Matrix3d e = (m * dt).exp();
  ad_ = e.topLeftCorner<2, 2>();
  bd_ = e.topRightCorner<2, 1>();
  cached_dt_ = dt;
}

double Admittance::step(double input, double dt) {
  if (!std::isfinite(input) || !std::isfinite(dt) || dt <= 0.0 || dt > kMaxStep) return x_(0);
  if (dt != cached_dt_) discretise(dt);
  const Eigen::Vector2d next = ad_ * x_ + bd_ * input;
  if (next.allFinite()) x_ = next;
  return x_(0);
}

}  // namespace core
}  // namespace fuzzy_walker
