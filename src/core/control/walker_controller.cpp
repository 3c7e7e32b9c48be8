#include "fuzzy_walker/core/control/walker_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fuzzy_walker {
namespace core {

bool parseTorqueSource(const std::string& text, TorqueSource* source) {
  if (text == "sensor") { *source = TorqueSource::Sensor; return true; }
  if (text == "grip") { *source = TorqueSource::Grip; return true; }
  return false;
}

const char* torqueSourceName(TorqueSource source) { return source == TorqueSource::Grip ? "grip" : "sensor"; }

std::string validate(const WalkerControllerParams& p) {
  const std::string why = validate(p.linear);
  if (!why.empty()) return "linear admittance: " + why;
  std::ostringstream w;
  if (p.torque_window < 1) w << "torque_window must be >= 1 (got " << p.torque_window << ")";
  else if (!std::isfinite(p.max_linear) || p.max_linear < 0.0) w << "max_linear must be finite and >= 0";
  else if (!std::isfinite(p.max_reverse) || p.max_reverse < 0.0) w << "max_reverse must be finite and >= 0";
  else if (!std::isfinite(p.max_angular) || p.max_angular < 0.0) w << "max_angular must be finite and >= 0";
  else if (p.torque_source != TorqueSource::Sensor && p.torque_source != TorqueSource::Grip)
    w << "torque_source must be sensor or grip";
  return w.str();
}

bool readWalkerControllerParams(const ParamSource& source, WalkerControllerParams* p, std::string* why) {
  WalkerControllerParams q;
  double max_angular_dps = 0.0;
  std::string torque_source;
  if (!ParamReader(source, why)
           .get("linear_mass", &q.linear.mass)
           .get("linear_damping", &q.linear.damping)
           .get("linear_stiffness", &q.linear.stiffness)
           .get("torque_window", &q.torque_window)
           .get("max_linear", &q.max_linear)
           .get("max_reverse", &q.max_reverse)
           .get("max_angular_dps", &max_angular_dps)
           .get("torque_source", &torque_source)
           .ok())
    return false;
  q.max_angular = max_angular_dps * M_PI / 180.0;  // the cfg speaks deg/s
  if (!parseTorqueSource(torque_source, &q.torque_source)) {
    if (why) *why = "torque_source must be sensor or grip (got '" + torque_source + "')";
    return false;
  }
  *p = q;
  return true;
}

bool WalkerController::configure(const WalkerControllerParams& params, std::string* error) {
  const std::string why = validate(params);
  if (!why.empty()) {
    if (error) *error = why;
    return false;
  }
  linear_.setParams(params.linear);  // keeps the state: retuning while walking does not jolt the walker
  if (!configured_ || static_cast<std::size_t>(params.torque_window) != torque_filter_.window())
    torque_filter_.setWindow(static_cast<std::size_t>(params.torque_window));
  else if (params.torque_source != params_.torque_source)
    torque_filter_.reset();  // the window must not average the two sources' torques into one
  params_ = params;
  configured_ = true;
  if (error) error->clear();
  return true;
}

void WalkerController::setLaw(std::shared_ptr<SteeringLaw> law) {
  if (law == law_) return;
  law_ = std::move(law);
  reset();  // the laws keep different state: the new one, and the walker, start from rest
}

void WalkerController::reset() {
  linear_.reset();
  torque_filter_.reset();
  if (law_) law_->reset();
}

ControlOutput WalkerController::step(const ControlInput& in, double dt) {
  ControlOutput out;
  if (!configured_) {
    out.note = "not configured";
    return out;
  }
  if (law_) law_->describe(&out.steering);
  const double torque = params_.torque_source == TorqueSource::Grip ? in.grip_torque : in.yaw_torque;
  const bool input_ok = in.handle_valid && std::isfinite(in.push_force) && std::isfinite(torque);
  if (!input_ok || in.contact != Contact::Held) {
    if (running_) ++resets_;
    running_ = false;
    reset();  // motion resumes from rest when the handle input returns
    out.note = !input_ok ? "no handle input" : in.contact == Contact::Doubtful ? "hand contact doubtful" : "no hand";
    return out;
  }
  running_ = true;
  torque_filter_.add(torque);
  out.torque_filtered = torque_filter_.value();
  const double v = linear_.step(in.push_force, dt);
  out.linear = std::max(-params_.max_reverse, std::min(params_.max_linear, v));
  double w = 0.0;  // [rad/s]
  if (law_) {
    SteeringInput s;
    s.torque = out.torque_filtered;
    s.push_force = in.push_force;
    s.angle_valid = in.angle_valid;
    s.angle_deg = in.angle_deg;
    s.turn_limit = params_.max_angular;
    w = law_->turnRate(s, dt, &out.steering);
    out.note = out.steering.note;
  } else {
    out.note = "no steering law: straight only";
  }
  if (!std::isfinite(w)) w = 0.0;
  out.angular = std::max(-params_.max_angular, std::min(params_.max_angular, w));
  if (out.linear != v && out.note.empty()) out.note = "linear speed limited";
  return out;
}

}  // namespace core
}  // namespace fuzzy_walker
