#pragma once
// Mass-damper-spring admittance (paper eqs. L(s), A(s)), discretised exactly for any dt.
#include <Eigen/Core>
#include <string>

namespace fuzzy_walker {
namespace core {

/// Coefficients of y/u = (1/m) / (s^2 + (b/m) s + k/m).
/// Linear: u = push force [N], y = v [m/s]; m [N s^3/m], b [N s^2/m], k [N s/m]; DC gain 1/k [(m/s)/N].
/// Angular: u = torque [N m], y = omega [rad/s]; J [N m s^3/rad], b_a [N m s^2/rad], k_a [N m s/rad].
struct AdmittanceParams {
  double mass{2.0};
  double damping{16.0};
  double stiffness{32.0};
};

/// Empty when m, b and k are finite and > 0 (the only case with a stable, non-drifting output); else the reason.
std::string validate(const AdmittanceParams& p);

/// One second-order channel. State x = [y, dy/dt]; the input is held constant over each step (zero-order hold),
/// and the step uses the matrix exponential of the augmented system, so it is exact for any dt and stable
/// whenever the continuous system is.
class Admittance {
 public:
  explicit Admittance(const AdmittanceParams& p = AdmittanceParams());
  /// Returns false (and keeps the old parameters) if validate(p) is not empty.
  bool setParams(const AdmittanceParams& p);
  const AdmittanceParams& params() const { return params_; }
  /// A step longer than this [s] is a gap in the data, not a control period: it is refused, and the caller
  /// (which knows the input went stale) decides whether to reset.
  static constexpr double kMaxStep = 1.0;
  /// Advances by dt [s] with `input` held; returns the new output. A non-finite input, or a dt that is
  /// non-finite, <= 0 or > kMaxStep, leaves the state unchanged and returns the previous (finite) output.
  double step(double input, double dt);
  double output() const { return x_(0); }
  double outputRate() const { return x_(1); }
  /// Sets the state directly (used to model an impulse: y = 0, dy/dt = 1/m).
  void setState(double y, double dydt);
  void reset() { x_.setZero(); }

 private:
  void discretise(double dt);
  AdmittanceParams params_;
  Eigen::Vector2d x_{Eigen::Vector2d::Zero()};
  double cached_dt_{-1.0};
  Eigen::Matrix2d ad_;
  Eigen::Vector2d bd_;
};

}  // namespace core
}  // namespace fuzzy_walker
