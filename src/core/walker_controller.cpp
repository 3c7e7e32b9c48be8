#include "fuzzy_walker/core/walker_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fuzzy_walker {
namespace core {

bool parseSteeringLaw(const std::string& text, SteeringLaw* law) {
  if (text == "fuzzy") { *law = SteeringLaw::Fuzzy; return true; }
  if (text == "admittance") { *law = SteeringLaw::Admittance; return true; }
  return false;
}

const char* steeringLawName(SteeringLaw law) { return law == SteeringLaw::Fuzzy ? "fuzzy" : "admittance"; }

bool parseTorqueSource(const std::string& text, TorqueSource* source) {
  if (text == "sensor") { *source = TorqueSource::Sensor; return true; }
  if (text == "grip") { *source = TorqueSource::Grip; return true; }
  return false;
}

const char* torqueSourceName(TorqueSource source) { return source == TorqueSource::Grip ? "grip" : "sensor"; }

std::string validate(const WalkerControllerParams& p) {
  std::string why = validate(p.linear);
  if (!why.empty()) return "linear admittance: " + why;
  why = validate(p.angular);
  if (!why.empty()) return "angular admittance: " + why;
  std::ostringstream w;
  if (p.torque_window < 1) w << "torque_window must be >= 1 (got " << p.torque_window << ")";
  else if (!std::isfinite(p.max_linear) || p.max_linear < 0.0) w << "max_linear must be finite and >= 0";
  else if (!std::isfinite(p.max_reverse) || p.max_reverse < 0.0) w << "max_reverse must be finite and >= 0";
  else if (!std::isfinite(p.max_angular) || p.max_angular < 0.0) w << "max_angular must be finite and >= 0";
  else if (!std::isfinite(p.turn_time_constant) || p.turn_time_constant < 0.0 || p.turn_time_constant > 10.0)
    w << "turn_time_constant must be in [0, 10] s";
  else if (p.torque_source != TorqueSource::Sensor && p.torque_source != TorqueSource::Grip)
    w << "torque_source must be sensor or grip";
  else return validate(p.adaptation);
  return w.str();
}

bool WalkerController::configure(const WalkerControllerParams& params, const FuzzySystem& fis, std::string* error) {
  std::string why = validate(params);
  if (why.empty()) why = validate(fis);
  if (!why.empty()) {
    if (error) *error = why;
    return false;
  }
  engine_.configure(fis);
  adaptation_.configure(params.adaptation, fis.angle[MIDDLE].center);
  linear_.setParams(params.linear);  // keeps the state: retuning while walking does not jolt the walker
  angular_.setParams(params.angular);
  if (!configured_ || static_cast<std::size_t>(params.torque_window) != torque_filter_.window())
    torque_filter_.setWindow(static_cast<std::size_t>(params.torque_window));
  else if (params.torque_source != params_.torque_source)
    torque_filter_.reset();  // the window must not average the two sources' torques into one
  params_ = params;
  configured_ = true;
  if (error) error->clear();
  return true;
}

void WalkerController::resetAdaptation() { adaptation_.reset(); }

void WalkerController::reset() {
  linear_.reset();
  angular_.reset();
  torque_filter_.reset();
  turn_smoothed_ = 0.0;
}

ControlOutput WalkerController::step(const ControlInput& in, double dt) {
  ControlOutput out;
  if (!configured_) {
    out.note = "not configured";
    return out;
  }
  out.middle_centre_deg = adaptation_.centre();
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
  if (law_ == SteeringLaw::Admittance) {
    w = angular_.step(out.torque_filtered, dt);
  } else if (in.angle_valid && std::isfinite(in.angle_deg)) {
    // the terms as calibrated, moved by what the adaptation learnt (0 while it is off)
    out.fuzzy = engine_.infer(out.torque_filtered, in.angle_deg - adaptation_.offset());
    w = out.fuzzy.valid ? out.fuzzy.turn_rate_dps * M_PI / 180.0 : 0.0;  // the engine's universe is in deg/s
    if (params_.turn_time_constant > 0.0 && std::isfinite(w)) {  // exact for a rate held over dt
      turn_smoothed_ += (1.0 - std::exp(-dt / params_.turn_time_constant)) * (w - turn_smoothed_);
      w = turn_smoothed_;
    }
    if (out.fuzzy.valid) {  // learns from this period for the next one
      const double limited = std::max(-params_.max_angular, std::min(params_.max_angular, w));
      adaptation_.step(engine_.system().angle, in.angle_deg, in.push_force, limited * 180.0 / M_PI, dt);
      out.adapting = adaptation_.learning();
    }
  } else {
    out.note = "abduction invalid: straight only";
    turn_smoothed_ = 0.0;  // straight at once, as without the smoothing: vision loss must not keep a turn
  }
  if (!std::isfinite(w)) w = 0.0;
  out.angular = std::max(-params_.max_angular, std::min(params_.max_angular, w));
  if (out.linear != v && out.note.empty()) out.note = "linear speed limited";
  return out;
}

}  // namespace core
}  // namespace fuzzy_walker
