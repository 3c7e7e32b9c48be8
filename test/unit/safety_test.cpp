#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "fuzzy_walker/core/safety/supervisor.h"

using namespace fuzzy_walker::core;

namespace {
constexpr double kDt = 0.02;
constexpr double kDeg = M_PI / 180.0;  // the tests speak deg/s, as the cfg does; the core takes rad/s

SafetyInputs healthy(double now, double v = 0.5, double w_dps = 30.0) {
  SafetyInputs s;
  s.now = now;
  s.cmd_linear = v;
  s.cmd_angular = w_dps * kDeg;
  s.cmd_time = now;
  s.push_force = 16.0;
  s.handle_time = now;
  s.contact = Contact::Held;
  s.ft_healthy = true;
  s.ft_healthy_time = now;
  s.vision_valid = true;
  s.vision_time = now;
  s.base_healthy = true;
  s.base_time = now;
  return s;
}

struct Rig {
  SafetySupervisor sup;
  double t{0};
  Rig() { EXPECT_TRUE(sup.configure(SafetyParams(), nullptr)); }
  SafetyOutput drive(double seconds, const std::function<void(SafetyInputs&)>& fault = nullptr) {
    SafetyOutput out;
    for (double end = t + seconds; t < end - 1e-9; t += kDt) {
      SafetyInputs s = healthy(t);
      if (fault) fault(s);
      out = sup.step(s, kDt);
    }
    return out;
  }
  double timeToZero(const std::function<void(SafetyInputs&)>& fault, SafetyRule* rule) {
    const double start = t;
    for (int i = 0; i < 200; ++i, t += kDt) {
      SafetyInputs s = healthy(t);
      fault(s);
      const SafetyOutput out = sup.step(s, kDt);
      *rule = out.rule;
      if (out.linear == 0.0 && out.angular == 0.0) return t - start;
    }
    return 1e9;
  }
};
}  // namespace

TEST(Safety, PassesAHealthyCommandWithinLimits) {
  Rig r;
  const SafetyOutput out = r.drive(3.0);
  EXPECT_EQ(out.rule, SafetyRule::Ok);
  EXPECT_NEAR(out.linear, 0.5, 1e-9);
  EXPECT_NEAR(out.angular, 30.0 * kDeg, 1e-9);
  EXPECT_NEAR(r.drive(3.0, [](SafetyInputs& s) { s.cmd_linear = 5.0; s.cmd_angular = 400 * kDeg; }).linear, 0.6, 1e-9);
  EXPECT_NEAR(r.sup.step(healthy(r.t, 5.0, 400), kDt).angular, 90.0 * kDeg, 1e-9);
}

TEST(Safety, AccelerationAndJerkAreLimited) {
  Rig r;
  SafetyInputs s = healthy(0.0, 0.6, 0.0);
  double v = 0, a = 0;
  for (int i = 0; i < 100; ++i) {
    s.now = s.cmd_time = s.handle_time = s.ft_healthy_time = s.vision_time = s.base_time = i * kDt;
    const double nv = r.sup.step(s, kDt).linear;
    const double na = (nv - v) / kDt;
    EXPECT_LE(na, 0.8 + 1e-9);
    EXPECT_LE((na - a) / kDt, 8.0 + 1e-6);
    v = nv;
    a = na;
  }
  EXPECT_NEAR(v, 0.6, 1e-9);
}

TEST(Safety, EveryFaultStopsWithin100ms) {
  const std::pair<SafetyRule, std::function<void(SafetyInputs&)>> faults[] = {
      {SafetyRule::BaseFault, [](SafetyInputs& s) { s.base_healthy = false; }},
      {SafetyRule::BaseFault, [](SafetyInputs& s) { s.base_time = -1; }},
      {SafetyRule::FtStale, [](SafetyInputs& s) { s.handle_time = s.now - 0.12; }},
      // from "after now": the clock went back (the guard clock is monotonic on the walker, but not in a bag)
      {SafetyRule::FtStale, [](SafetyInputs& s) { s.handle_time = s.now + 1.0; }},
      {SafetyRule::NoHand, [](SafetyInputs& s) { s.contact = Contact::Released; }},
      {SafetyRule::ContactDoubtful, [](SafetyInputs& s) { s.contact = Contact::Doubtful; }},
      {SafetyRule::FtStale, [](SafetyInputs& s) { s.push_force = std::nan(""); }},
      {SafetyRule::FtUnhealthy, [](SafetyInputs& s) { s.ft_healthy = false; }},
      {SafetyRule::BadCommand, [](SafetyInputs& s) { s.cmd_linear = std::nan(""); }},
      {SafetyRule::BadCommand, [](SafetyInputs& s) { s.cmd_angular = INFINITY; }},
      {SafetyRule::BadCommand, [](SafetyInputs& s) { s.cmd_time = s.now - 1.0; }},
      {SafetyRule::EStop, [](SafetyInputs& s) { s.estop = true; }},
  };
  for (const auto& f : faults) {
    Rig r;
    r.drive(3.0, [](SafetyInputs& s) { s.cmd_linear = 0.6; s.cmd_angular = 90 * kDeg; });
    SafetyRule rule;
    const double t = r.timeToZero(f.second, &rule);
    EXPECT_EQ(rule, f.first);
    EXPECT_LE(t, 0.1) << safetyRuleName(f.first);
    if (f.first == SafetyRule::EStop) {
      EXPECT_EQ(t, 0.0);  // not rate limited
    }
  }
}

TEST(Safety, DeadmanAfterTheHoldTimeAndResumeFromZero) {
  Rig r;
  r.drive(3.0);
  SafetyRule rule;
  const double t = r.timeToZero([](SafetyInputs& s) { s.push_force = 1.0; }, &rule);
  EXPECT_EQ(rule, SafetyRule::NoHand);
  EXPECT_GT(t, 0.3 - 1e-9);   // the hold time first
  EXPECT_LE(t, 0.3 + 0.1);    // then a stop within 100 ms
  // the hand returns: speed ramps up from zero under the acceleration limit
  const SafetyOutput first = r.sup.step(healthy(r.t), kDt);
  EXPECT_EQ(first.rule, SafetyRule::Ok);
  EXPECT_LE(first.linear, 0.8 * kDt + 1e-9);
}

// A hand leaving the handle mid-turn: the turn ends in the first period, the speed within the fault
// deceleration; the walker resumes, from rest, once the contact is held again (doubt does not latch).
TEST(Safety, DoubtfulContactEndsTheTurnAtOnceAndDoesNotLatch) {
  Rig r;
  r.drive(3.0, [](SafetyInputs& s) { s.cmd_linear = 0.5; s.cmd_angular = 89 * kDeg; });
  SafetyInputs s = healthy(r.t, 0.5, 89);
  s.contact = Contact::Doubtful;
  SafetyOutput out = r.sup.step(s, kDt);
  EXPECT_EQ(out.rule, SafetyRule::ContactDoubtful);
  EXPECT_EQ(out.angular, 0.0);
  EXPECT_GT(out.linear, 0.0);  // through the fault deceleration, not a step (the base could not follow one)
  EXPECT_NEAR(out.linear, 0.5 - SafetyParams().fault_linear_decel * kDt, 1e-9);
  SafetyRule rule;
  const double t = r.timeToZero([](SafetyInputs& x) { x.contact = Contact::Doubtful; }, &rule);
  EXPECT_LE(t, 0.5 / SafetyParams().fault_linear_decel + kDt);
  r.t += kDt;
  out = r.sup.step(healthy(r.t, 0.5, 89), kDt);
  EXPECT_EQ(out.rule, SafetyRule::Ok);
  EXPECT_LE(out.linear, 0.8 * kDt + 1e-9);
  EXPECT_LE(out.angular, 180 * kDeg * kDt + 1e-9);
  // released after a doubt: still no turn, and no_hand wins over doubt
  s = healthy(r.t, 0.5, 89);
  s.contact = Contact::Released;
  out = r.sup.step(s, kDt);
  EXPECT_EQ(out.rule, SafetyRule::NoHand);
  EXPECT_EQ(out.angular, 0.0);
}

TEST(Safety, VisionLossDegradesToStraightAndSlow) {
  Rig r;
  r.drive(3.0, [](SafetyInputs& s) { s.cmd_linear = 0.6; s.cmd_angular = 60 * kDeg; });
  SafetyOutput out;
  double t_degraded = -1;
  const double start = r.t;
  for (int i = 0; i < 50; ++i, r.t += kDt) {
    SafetyInputs s = healthy(r.t, 0.6, 60);
    s.vision_valid = false;
    out = r.sup.step(s, kDt);
    if (t_degraded < 0 && out.angular == 0.0 && out.linear <= 0.3 + 1e-9) t_degraded = r.t - start;
  }
  EXPECT_EQ(out.rule, SafetyRule::VisionDegraded);
  EXPECT_TRUE(out.degraded);
  EXPECT_EQ(out.angular, 0.0);
  EXPECT_NEAR(out.linear, 0.3, 1e-9);
  EXPECT_GE(t_degraded, 0.0);
  EXPECT_LE(t_degraded, 0.1);
}

TEST(Safety, RefusesParametersOutsideTheSafeRanges) {
  SafetySupervisor s;
  SafetyParams p;
  p.max_angular = 120 * kDeg;
  std::string why;
  EXPECT_FALSE(s.configure(p, &why));
  EXPECT_NE(why.find("max_angular"), std::string::npos);
  p = SafetyParams();
  p.ft_timeout = std::nan("");
  EXPECT_FALSE(s.configure(p, &why));
  p = SafetyParams();
  p.degraded_max_linear = 1.0;
  EXPECT_FALSE(s.configure(p, &why));
  EXPECT_TRUE(s.configure(SafetyParams(), &why));
}

TEST(Safety, CommandsZeroUntilConfigured) {
  SafetySupervisor s;
  const SafetyOutput out = s.step(healthy(0.0), kDt);
  EXPECT_EQ(out.rule, SafetyRule::Unconfigured);
  EXPECT_EQ(out.linear, 0.0);
  EXPECT_EQ(out.angular, 0.0);
  SafetyParams bad;
  bad.max_linear = 9.0;
  EXPECT_FALSE(s.configure(bad, nullptr));
  EXPECT_EQ(s.step(healthy(kDt), kDt).rule, SafetyRule::Unconfigured);
}

TEST(Safety, ASecondCommanderIsABadCommand) {
  Rig r;
  r.drive(3.0);
  SafetyRule rule;
  const double t = r.timeToZero([](SafetyInputs& s) { s.commanders = 2; }, &rule);
  EXPECT_EQ(rule, SafetyRule::BadCommand);
  EXPECT_LE(t, 0.1);
  SafetyInputs s = healthy(r.t);
  s.commanders = 2;
  EXPECT_EQ(r.sup.step(s, kDt).reason, "more than one commander");
  r.t += kDt;
  EXPECT_EQ(r.sup.step(healthy(r.t), kDt).rule, SafetyRule::Ok);  // back to one: resumes from rest
}

TEST(Safety, TheCeilingBoundsEachLimitInItsUnsafeDirection) {
  const SafetyParams ceiling;  // the defaults as the launch ceiling
  EXPECT_EQ(checkCeiling(ceiling, ceiling), "");
  SafetyParams p = ceiling;
  p.max_linear = 0.5;  // tighter: fine
  p.deadman_force = 5.0;
  p.fault_linear_decel = 10.0;
  EXPECT_EQ(checkCeiling(p, ceiling), "");
  struct Case { const char* name; std::function<void(SafetyParams&)> loosen; };
  const Case cases[] = {
      {"max_linear", [](SafetyParams& x) { x.max_linear += 0.1; }},
      {"max_reverse", [](SafetyParams& x) { x.max_reverse += 0.05; }},
      {"max_angular", [](SafetyParams& x) { x.max_angular += 0.1; }},
      {"linear_accel", [](SafetyParams& x) { x.linear_accel += 0.1; }},
      {"linear_jerk", [](SafetyParams& x) { x.linear_jerk += 1.0; }},
      {"angular_accel", [](SafetyParams& x) { x.angular_accel += 0.1; }},
      {"deadman_hold", [](SafetyParams& x) { x.deadman_hold += 0.1; }},
      {"ft_timeout", [](SafetyParams& x) { x.ft_timeout += 0.01; }},
      {"vision_timeout", [](SafetyParams& x) { x.vision_timeout += 0.1; }},
      {"base_timeout", [](SafetyParams& x) { x.base_timeout += 0.1; }},
      {"deadman_force", [](SafetyParams& x) { x.deadman_force -= 1.0; }},
      {"linear_decel", [](SafetyParams& x) { x.linear_decel -= 0.5; }},
      {"fault_linear_decel", [](SafetyParams& x) { x.fault_linear_decel -= 1.0; }},
      {"fault_angular_decel", [](SafetyParams& x) { x.fault_angular_decel -= 1.0; }},
  };
  for (const Case& c : cases) {
    SafetyParams q = ceiling;
    c.loosen(q);
    const std::string why = checkCeiling(q, ceiling);
    EXPECT_EQ(why.rfind(c.name, 0), 0u) << c.name << ": " << why;
  }
  p = ceiling;
  p.max_linear = std::nan("");
  EXPECT_NE(checkCeiling(p, ceiling), "");
}

// A late tick does not count its own lateness in an input's age: after a 130 ms stall of the process, the F/T
// sample from just before the stall is still fresh on the late tick; on the next tick, on time, the same sample
// is stale. A negative or non-finite lateness is no lateness.
TEST(Safety, ALateTickDoesNotCountItsLatenessInTheInputsAge) {
  Rig r;
  r.drive(3.0);
  SafetyInputs s = healthy(r.t);
  s.handle_time = r.t - 0.13;
  s.cmd_time = s.base_time = s.ft_healthy_time = s.vision_time = r.t - 0.13;
  s.lateness = 0.11;  // the tick was due 110 ms ago
  EXPECT_EQ(r.sup.step(s, kDt).rule, SafetyRule::Ok);
  for (double bad : {0.0, -1.0, std::nan("")}) {
    s.lateness = bad;
    EXPECT_EQ(r.sup.step(s, kDt).rule, SafetyRule::FtStale) << bad;
  }
  // the lateness excuses only itself: a sample older than timeout + lateness is stale on the late tick too
  s.lateness = 0.11;
  s.handle_time = r.t - 0.25;
  EXPECT_EQ(r.sup.step(s, kDt).rule, SafetyRule::FtStale);
  // and an input from after now (a clock that went back) stays stale whatever the lateness
  s.handle_time = r.t + 0.05;
  EXPECT_EQ(r.sup.step(s, kDt).rule, SafetyRule::FtStale);
}
