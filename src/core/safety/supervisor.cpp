#include "fuzzy_walker/core/safety/supervisor.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fuzzy_walker {
namespace core {
namespace {
constexpr double kDeg = M_PI / 180.0;  // the safe ranges of turn rates are given in deg/s, as in Safety.cfg
bool in(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }
double clamp(double x, double lo, double hi) { return std::max(lo, std::min(hi, x)); }
double toward(double x, double target, double step) { return x < target ? std::min(target, x + step) : std::max(target, x - step); }
}  // namespace

std::string validate(const SafetyParams& p) {
  struct Check { const char* name; double v, lo, hi; };
  const Check checks[] = {{"deadman_force", p.deadman_force, 0.5, 30.0},   {"deadman_hold", p.deadman_hold, 0.0, 2.0},
                          {"ft_timeout", p.ft_timeout, 0.005, 0.5},       {"vision_timeout", p.vision_timeout, 0.02, 2.0},
                          {"base_timeout", p.base_timeout, 0.05, 1.0},    {"max_linear", p.max_linear, 0.0, 1.5},
                          {"max_reverse", p.max_reverse, 0.0, 0.3},       {"max_angular", p.max_angular, 0.0, 90.0 * kDeg},
                          {"degraded_max_linear", p.degraded_max_linear, 0.0, 1.5},
                          {"linear_accel", p.linear_accel, 0.05, 3.0},    {"linear_decel", p.linear_decel, 0.05, 5.0},
                          {"linear_jerk", p.linear_jerk, 0.1, 50.0},      {"angular_accel", p.angular_accel, 5.0 * kDeg, 1000.0 * kDeg},
                          {"fault_linear_decel", p.fault_linear_decel, 2.0, 20.0},
                          {"fault_angular_decel", p.fault_angular_decel, 300.0 * kDeg, 5000.0 * kDeg}};
  for (const Check& c : checks)
    if (!in(c.v, c.lo, c.hi)) {
      std::ostringstream w;
      w << c.name << " = " << c.v << " is outside its safe range [" << c.lo << ", " << c.hi << "]";
      return w.str();
    }
  if (p.degraded_max_linear > p.max_linear) return "degraded_max_linear must not exceed max_linear";
  return std::string();
}

std::string checkCeiling(const SafetyParams& p, const SafetyParams& c) {
  struct Bound { const char* name; const char* unit; double SafetyParams::*field; bool upper; };
  static const Bound bounds[] = {
      {"max_linear", "m/s", &SafetyParams::max_linear, true},
      {"max_reverse", "m/s", &SafetyParams::max_reverse, true},
      {"max_angular", "rad/s", &SafetyParams::max_angular, true},
      {"degraded_max_linear", "m/s", &SafetyParams::degraded_max_linear, true},
      {"linear_accel", "m/s^2", &SafetyParams::linear_accel, true},
      {"linear_jerk", "m/s^3", &SafetyParams::linear_jerk, true},
      {"angular_accel", "rad/s^2", &SafetyParams::angular_accel, true},
      {"deadman_hold", "s", &SafetyParams::deadman_hold, true},
      {"ft_timeout", "s", &SafetyParams::ft_timeout, true},
      {"vision_timeout", "s", &SafetyParams::vision_timeout, true},
      {"base_timeout", "s", &SafetyParams::base_timeout, true},
      {"deadman_force", "N", &SafetyParams::deadman_force, false},
      {"linear_decel", "m/s^2", &SafetyParams::linear_decel, false},
      {"fault_linear_decel", "m/s^2", &SafetyParams::fault_linear_decel, false},
      {"fault_angular_decel", "rad/s^2", &SafetyParams::fault_angular_decel, false},
  };
  constexpr double kSlack = 1e-9;  // a value equal to its ceiling, after a deg/s round trip, is within it
  for (const Bound& b : bounds) {
    const double v = p.*b.field, lim = c.*b.field;
    const bool past = !std::isfinite(v) || (b.upper ? v > lim + kSlack * std::max(1.0, std::fabs(lim))
                                                    : v < lim - kSlack * std::max(1.0, std::fabs(lim)));
    if (past) {
      std::ostringstream w;
      w << b.name << " = " << v << " " << b.unit << " is " << (b.upper ? "above" : "below") << " its launch ceiling "
        << lim << " " << b.unit;
      return w.str();
    }
  }
  return std::string();
}

const char* safetyRuleName(SafetyRule r) {
  switch (r) {
    case SafetyRule::Ok: return "ok";
    case SafetyRule::Unconfigured: return "unconfigured";
    case SafetyRule::EStop: return "estop";
    case SafetyRule::BaseFault: return "base_fault";
    case SafetyRule::FtStale: return "ft_stale";
    case SafetyRule::FtUnhealthy: return "ft_unhealthy";
    case SafetyRule::NoHand: return "no_hand";
    case SafetyRule::ContactDoubtful: return "contact_doubtful";
    case SafetyRule::BadCommand: return "bad_command";
    case SafetyRule::VisionDegraded: return "vision_degraded";
  }
  return "?";
}

bool SafetySupervisor::configure(const SafetyParams& p, std::string* error) {
  const std::string why = validate(p);
  if (!why.empty()) {
    if (error) *error = why;
    return false;
  }
  p_ = p;
  configured_ = true;
  return true;
}

void SafetySupervisor::reset() {
  v_ = a_ = w_ = 0.0;
  hand_absent_since_ = -1;
}

SafetyOutput SafetySupervisor::step(const SafetyInputs& s, double dt) {
  SafetyOutput out;
  if (!(dt > 0.0) || !std::isfinite(dt)) dt = 0.0;
  // fresh: seen, and no older than the timeout, not counting the step's own lateness; an input from "after now"
  // (a clock that went back) is not fresh
  const double lateness = std::isfinite(s.lateness) && s.lateness > 0.0 ? s.lateness : 0.0;
  auto fresh = [&](double t, double timeout) {
    return t >= 0 && s.now - t >= 0.0 && std::max(0.0, s.now - t - lateness) <= timeout;
  };

  // deadman: the push stays below the threshold for longer than the hold time
  const bool handle_fresh = fresh(s.handle_time, p_.ft_timeout) && std::isfinite(s.push_force);
  if (handle_fresh && s.push_force < p_.deadman_force) {
    if (hand_absent_since_ < 0) hand_absent_since_ = s.now;
  } else if (handle_fresh) {
    hand_absent_since_ = -1;
  }

  double v_target = s.cmd_linear, w_target = s.cmd_angular;
  const bool cmd_ok = std::isfinite(v_target) && std::isfinite(w_target);
  const bool cmd_fresh = fresh(s.cmd_time, 2.0 * p_.ft_timeout + 0.05);
  if (!configured_) {
    out.rule = SafetyRule::Unconfigured;
    out.reason = "no valid safety configuration (see the supervisor's log)";
    v_ = a_ = w_ = 0.0;
    return out;
  }
  if (s.estop) {
    out.rule = SafetyRule::EStop;
    out.reason = "e-stop engaged; release explicitly";
  } else if (s.require_base && (!fresh(s.base_time, p_.base_timeout) || !s.base_healthy)) {
    out.rule = SafetyRule::BaseFault;
    out.reason = fresh(s.base_time, p_.base_timeout) ? "base reports a fault (see base diagnostics)" : "no base health report";
  } else if (!handle_fresh) {
    out.rule = SafetyRule::FtStale;
    out.reason = "F/T input stale or invalid";
  } else if (!fresh(s.ft_healthy_time, p_.base_timeout) || !s.ft_healthy) {
    out.rule = SafetyRule::FtUnhealthy;
    out.reason = "F/T driver reports unhealthy";
  } else if (s.contact == Contact::Released) {
    out.rule = SafetyRule::NoHand;
    out.reason = "hand released the handle";
  } else if (hand_absent_since_ >= 0 && s.now - hand_absent_since_ > p_.deadman_hold) {
    out.rule = SafetyRule::NoHand;
    out.reason = "no push on the handle";
  } else if (s.contact != Contact::Held) {
    out.rule = SafetyRule::ContactDoubtful;
    out.reason = "hand contact doubtful: stopping";
  } else if (!cmd_ok || !cmd_fresh || s.commanders > 1) {
    out.rule = SafetyRule::BadCommand;
    out.reason = !cmd_ok ? "non-finite command" : s.commanders > 1 ? "more than one commander" : "no fresh command";
  } else if (!fresh(s.vision_time, p_.vision_timeout) || !s.vision_valid) {
    out.rule = SafetyRule::VisionDegraded;
    out.reason = "vision lost: straight ahead, reduced speed";
    out.degraded = true;
  }

  if (out.rule == SafetyRule::EStop) {  // at once, no rate limit
    v_ = a_ = w_ = 0.0;
    return out;
  }
  const bool fault = out.rule != SafetyRule::Ok && out.rule != SafetyRule::VisionDegraded;
  if (fault || !cmd_ok) v_target = w_target = 0.0;
  const double v_max = out.degraded ? p_.degraded_max_linear : p_.max_linear;
  v_target = clamp(v_target, -p_.max_reverse, v_max);
  w_target = out.degraded ? 0.0 : clamp(w_target, -p_.max_angular, p_.max_angular);

  // linear: jerk-limited speeding up, rate-limited slowing down (steeper for a fault)
  const bool slowing = std::fabs(v_target) < std::fabs(v_) || v_target * v_ < 0;
  if (slowing) {
    const double decel = (fault || out.degraded) ? p_.fault_linear_decel : p_.linear_decel;
    a_ = 0.0;
    v_ = toward(v_, v_target, decel * dt);
  } else {
    const double a_want = clamp((v_target - v_) / std::max(dt, 1e-6), -p_.linear_accel, p_.linear_accel);
    a_ = toward(a_, a_want, p_.linear_jerk * dt);
    v_ += a_ * dt;
    if ((a_ > 0 && v_ > v_target) || (a_ < 0 && v_ < v_target)) {
      v_ = v_target;
      a_ = 0.0;
    }
  }
  const bool w_slowing = std::fabs(w_target) < std::fabs(w_) || w_target * w_ < 0;
  const double w_rate = (w_slowing && (fault || out.degraded)) ? p_.fault_angular_decel : p_.angular_accel;
  // A hand leaving the handle (doubtful, then released) ends the turn at once: the user may be falling, and a
  // walker still turning under them swings its frame away. The base's own steering rate limits the rest.
  const bool hand_leaving = s.contact != Contact::Held &&
                            (out.rule == SafetyRule::ContactDoubtful || out.rule == SafetyRule::NoHand);
  if (hand_leaving) w_ = 0.0;
  else w_ = toward(w_, w_target, w_rate * dt);
  if (!std::isfinite(v_) || !std::isfinite(w_)) v_ = a_ = w_ = 0.0;
  out.linear = v_;
  out.angular = w_;
  return out;
}

}  // namespace core
}  // namespace fuzzy_walker
