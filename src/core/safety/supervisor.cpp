#include "fuzzy_walker/core/safety/supervisor.h"

#include "fuzzy_walker/core/ceiling.h"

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
std::string fmt(double v, int precision = 1) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << v;
  return s.str();
}
}  // namespace

std::string validate(const SafetyParams& p) {
  struct Check { const char* name; double v, lo, hi; };
  const Check checks[] = {{"deadman_force", p.deadman_force, 0.5, 30.0},   {"deadman_hold", p.deadman_hold, 0.0, 2.0},
                          {"ft_timeout", p.ft_timeout, 0.005, 0.5},       {"vision_timeout", p.vision_timeout, 0.02, 2.0},
                          {"base_timeout", p.base_timeout, 0.05, 1.0},    {"max_linear", p.max_linear, 0.0, 1.0},
                          {"max_reverse", p.max_reverse, 0.0, 0.3},       {"max_angular", p.max_angular, 0.0, 90.0 * kDeg},
                          {"degraded_max_linear", p.degraded_max_linear, 0.0, 1.0},
                          {"linear_accel", p.linear_accel, 0.05, 3.0},    {"linear_decel", p.linear_decel, 0.05, 5.0},
                          {"linear_jerk", p.linear_jerk, 0.1, 50.0},      {"angular_accel", p.angular_accel, 5.0 * kDeg, 1000.0 * kDeg},
                          {"fault_linear_decel", p.fault_linear_decel, 2.0, 20.0},
                          {"fault_angular_decel", p.fault_angular_decel, 300.0 * kDeg, 5000.0 * kDeg},
                          {"max_push", p.max_push, 10.0, 200.0},          {"max_load", p.max_load, 50.0, 1000.0},
                          {"max_load_rate", p.max_load_rate, 100.0, 10000.0}};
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
  using B = CeilingBound<SafetyParams>;
  return checkCeilingBounds<SafetyParams>(p, c, {
      B{"max_linear", "m/s", &SafetyParams::max_linear, true},
      B{"max_reverse", "m/s", &SafetyParams::max_reverse, true},
      B{"max_angular", "rad/s", &SafetyParams::max_angular, true},
      B{"degraded_max_linear", "m/s", &SafetyParams::degraded_max_linear, true},
      B{"linear_accel", "m/s^2", &SafetyParams::linear_accel, true},
      B{"linear_jerk", "m/s^3", &SafetyParams::linear_jerk, true},
      B{"angular_accel", "rad/s^2", &SafetyParams::angular_accel, true},
      B{"deadman_hold", "s", &SafetyParams::deadman_hold, true},
      B{"ft_timeout", "s", &SafetyParams::ft_timeout, true},
      B{"vision_timeout", "s", &SafetyParams::vision_timeout, true},
      B{"base_timeout", "s", &SafetyParams::base_timeout, true},
      B{"max_push", "N", &SafetyParams::max_push, true},
      B{"max_load", "N", &SafetyParams::max_load, true},
      B{"max_load_rate", "N/s", &SafetyParams::max_load_rate, true},
      B{"deadman_force", "N", &SafetyParams::deadman_force, false},
      B{"linear_decel", "m/s^2", &SafetyParams::linear_decel, false},
      B{"fault_linear_decel", "m/s^2", &SafetyParams::fault_linear_decel, false},
      B{"fault_angular_decel", "rad/s^2", &SafetyParams::fault_angular_decel, false},
  });
}

const char* safetyRuleName(SafetyRule r) {
  switch (r) {
    case SafetyRule::Ok: return "ok";
    case SafetyRule::Unconfigured: return "unconfigured";
    case SafetyRule::EStop: return "estop";
    case SafetyRule::BaseFault: return "base_fault";
    case SafetyRule::FtStale: return "ft_stale";
    case SafetyRule::FtUnhealthy: return "ft_unhealthy";
    case SafetyRule::Overload: return "overload";
    case SafetyRule::BadCommand: return "bad_command";
    case SafetyRule::Disarmed: return "disarmed";
    case SafetyRule::NoHand: return "no_hand";
    case SafetyRule::ContactDoubtful: return "contact_doubtful";
    case SafetyRule::VisionDegraded: return "vision_degraded";
  }
  return "?";
}

bool latches(SafetyRule r) {
  switch (r) {
    case SafetyRule::EStop:
    case SafetyRule::BaseFault:
    case SafetyRule::FtStale:
    case SafetyRule::FtUnhealthy:
    case SafetyRule::Overload:
    case SafetyRule::BadCommand:
      return true;
    default:
      return false;
  }
}

double LoadRise::update(double load, double t) {
  if (!std::isfinite(load) || !std::isfinite(t) || (!samples_.empty() && t < samples_.back().t)) {
    reset();
    if (!std::isfinite(load) || !std::isfinite(t)) return rate_;
  }
  while (!samples_.empty() && t - samples_.front().t > window_) samples_.pop_front();
  samples_.push_back({t, load});
  double lowest = load;
  for (const Sample& s : samples_) lowest = std::min(lowest, s.load);
  rate_ = (load - lowest) / window_;
  return rate_;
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

std::vector<ArmCondition> SafetySupervisor::armingConditions(const SafetyInputs& s, const ArmRequest& r) const {
  auto fresh = [&](double t, double timeout) { return t >= 0 && s.now - t >= 0.0 && s.now - t <= timeout; };
  const bool handle_fresh = fresh(s.handle_time, p_.ft_timeout) && std::isfinite(s.push_force);
  std::vector<ArmCondition> c;
  c.push_back({"configured", configured_, configured_ ? "a safety configuration is in force"
                                                      : "no valid safety configuration: see the supervisor's log"});
  c.push_back({"estop", !s.estop, s.estop ? "the e-stop is engaged: release it (safety/release_estop) once safe"
                                          : "released"});
  const bool ft = fresh(s.ft_healthy_time, p_.base_timeout) && s.ft_healthy;
  c.push_back({"ft_healthy", ft, ft ? "the F/T driver reports healthy" : "the F/T driver reports unhealthy or nothing"});
  c.push_back({"ft_fresh", handle_fresh, handle_fresh ? "handle input fresh" : "no fresh handle input (ft/handle)"});
  c.push_back({"tared", s.tared, s.tared ? "a host tare holds for this F/T stream"
                                         : "no host tare since the F/T stream started: with nobody touching the "
                                           "handle, call ft/tare"});
  const bool released = handle_fresh && s.contact == Contact::Released;
  c.push_back({"handle_released", released, released ? "nobody holds the handle"
                                                      : std::string("the handle is ") + contactName(s.contact) +
                                                            ": nobody holds it while the walker is armed (the "
                                                            "participant takes it after)"});
  const bool base = !s.require_base || (fresh(s.base_time, p_.base_timeout) && s.base_healthy);
  c.push_back({"base_ready", base, base ? "the base is in CAN command mode without error"
                                        : "the base is not ready (see its diagnostics: e-stop, remote, mode, errors)"});
  c.push_back({"base_link", !s.require_base || r.base_link_ok, r.base_link});
  c.push_back({"working_side", r.side_ok, r.side});
  const bool commanding = fresh(s.cmd_time, 2.0 * p_.ft_timeout + 0.05) && std::isfinite(s.cmd_linear) &&
                          std::isfinite(s.cmd_angular);
  c.push_back({"commanding", commanding, commanding ? "the controller commands (cmd/vel)"
                                                    : "no fresh, finite command on cmd/vel: is the controller running?"});
  c.push_back({"one_commander", s.commanders <= 1, s.commanders <= 1 ? "one publisher on cmd/vel"
                                                                     : std::to_string(s.commanders) + " publishers on cmd/vel"});
  const bool calm = !handle_fresh || (s.push_force <= p_.max_push && s.vertical_load <= p_.max_load);
  c.push_back({"no_overload", calm, calm ? "no overload on the handle"
                                         : "push " + fmt(s.push_force) + " N, load " + fmt(s.vertical_load) + " N on the handle"});
  return c;
}

bool SafetySupervisor::arm(const SafetyInputs& in, const ArmRequest& request, std::string* answer) {
  std::ostringstream failed;
  int n = 0;
  for (const ArmCondition& c : armingConditions(in, request))
    if (!c.ok) failed << (n++ ? "; " : "") << c.name << ": " << c.detail;
  if (n) {
    if (answer) *answer = "not armed: " + failed.str();
    return false;
  }
  armed_ = true;
  disarmed_by_.clear();
  latched_by_fault_ = false;
  reset();  // from rest
  if (answer) *answer = "armed";
  return true;
}

void SafetySupervisor::disarm(const std::string& why) {
  if (armed_) {
    disarmed_by_ = why;
    latched_by_fault_ = false;
  }
  armed_ = false;
}

SafetySupervisor::SafetySupervisor(double period, double max_stall) {
  const bool ok = std::isfinite(period) && period > 0 && std::isfinite(max_stall) && max_stall >= period;
  period_ = ok ? period : kDefaultPeriod;
  max_stall_ = ok ? max_stall : kDefaultMaxStall;
}

SafetyOutput SafetySupervisor::step(const SafetyInputs& s, double dt) {
  SafetyOutput out;
  if (!(dt > 0.0) || !std::isfinite(dt)) dt = 0.0;
  // fresh: seen, and no older than the timeout, not counting this stage's own stall up to one period; an input
  // from "after now" (a clock that went back) is not fresh
  const double lateness = std::isfinite(s.lateness) && s.lateness > 0.0 ? s.lateness : 0.0;
  const double excused = std::min(lateness, period_);
  auto fresh = [&](double t, double timeout) {
    return t >= 0 && s.now - t >= 0.0 && std::max(0.0, s.now - t - excused) <= timeout;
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
  // the faults in force, in priority order; the first is reported, every latching one disarms
  struct Fault { SafetyRule rule; std::string reason; };
  std::vector<Fault> faults;
  if (s.estop) faults.push_back({SafetyRule::EStop, "e-stop engaged; release it explicitly (safety/release_estop)"});
  if (s.require_base && (!fresh(s.base_time, p_.base_timeout) || !s.base_healthy))
    faults.push_back({SafetyRule::BaseFault, fresh(s.base_time, p_.base_timeout) ? "base reports a fault (see base diagnostics)"
                                                                                : "no base health report"});
  if (!handle_fresh) faults.push_back({SafetyRule::FtStale, "F/T input stale or invalid"});
  if (!fresh(s.ft_healthy_time, p_.base_timeout) || !s.ft_healthy)
    faults.push_back({SafetyRule::FtUnhealthy, "F/T driver reports unhealthy"});
  if (handle_fresh) {
    if (s.push_force > p_.max_push)
      faults.push_back({SafetyRule::Overload, "push " + fmt(s.push_force) + " N above max_push " + fmt(p_.max_push) + " N"});
    else if (std::isfinite(s.vertical_load) && s.vertical_load > p_.max_load)
      faults.push_back({SafetyRule::Overload, "load " + fmt(s.vertical_load) + " N above max_load " + fmt(p_.max_load) +
                                                  " N: a fall onto the handle?"});
    else if (std::isfinite(s.load_rate) && s.load_rate > p_.max_load_rate)
      faults.push_back({SafetyRule::Overload, "load rising " + fmt(s.load_rate, 0) + " N/s, above max_load_rate " +
                                                  fmt(p_.max_load_rate, 0) + " N/s: a fall onto the handle?"});
  }
  if (!cmd_ok || !cmd_fresh || s.commanders > 1)
    faults.push_back({SafetyRule::BadCommand, !cmd_ok ? "non-finite command" : s.commanders > 1 ? "more than one commander"
                                                                                             : "no fresh command"});
  if (armed_) {
    // a stall first: the inputs it makes look stale are its doing, not their sources'
    std::string cause;
    if (lateness > max_stall_)
      cause = "stall: this stage did not run for " + fmt(1e3 * lateness, 0) + " ms (more than " +
              fmt(1e3 * max_stall_, 0) + " ms)";
    for (const Fault& f : faults)
      if (cause.empty() && latches(f.rule)) cause = std::string(safetyRuleName(f.rule)) + ": " + f.reason;
    if (cause.empty() && !s.tared) cause = "tare lost: the F/T stream restarted; tare (ft/tare) and re-arm";
    if (!cause.empty()) {
      armed_ = false;
      disarmed_by_ = cause;
      latched_by_fault_ = true;
    }
  }
  out.armed = armed_;
  out.latched = !armed_ && latched_by_fault_ ? disarmed_by_ : std::string();
  if (!faults.empty()) {
    out.rule = faults.front().rule;
    out.reason = faults.front().reason;
  } else if (!armed_) {
    out.rule = SafetyRule::Disarmed;
    out.reason = disarmed_by_.empty() ? "not armed: call safety/arm once preflight passes"
                                      : "disarmed by " + disarmed_by_ + "; re-arm with safety/arm";
  } else if (s.contact == Contact::Released) {
    out.rule = SafetyRule::NoHand;
    out.reason = "hand released the handle";
  } else if (hand_absent_since_ >= 0 && s.now - hand_absent_since_ > p_.deadman_hold) {
    out.rule = SafetyRule::NoHand;
    out.reason = "no push on the handle";
  } else if (s.contact != Contact::Held) {
    out.rule = SafetyRule::ContactDoubtful;
    out.reason = "hand contact doubtful: stopping";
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
