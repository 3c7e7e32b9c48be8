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
  s.tared = true;
  return s;
}

// what the nodelet finds about the launch at an arm request: all as it should be
ArmRequest fine() {
  ArmRequest r;
  r.base_link_ok = r.side_ok = true;
  r.base_link = "inproc:ranger";
  r.side = "right";
  return r;
}

// The operator arms: the participant stands with the hands off the handle, then grips.
bool armAt(SafetySupervisor& sup, double now, std::string* answer = nullptr) {
  SafetyInputs s = healthy(now);
  s.contact = Contact::Released;
  s.push_force = 0.0;
  return sup.arm(s, fine(), answer);
}

struct Rig {
  SafetySupervisor sup;
  double t{0};
  Rig() {
    EXPECT_TRUE(sup.configure(SafetyParams(), nullptr));
    std::string answer;
    EXPECT_TRUE(armAt(sup, t, &answer)) << answer;
  }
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
      // from "after now": the clock went back (the watchdog clock is monotonic on the walker, but not in a bag)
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
  p = SafetyParams();
  p.max_linear = 1.1;  // a walker's speed, at most 1 m/s
  EXPECT_FALSE(s.configure(p, &why));
  EXPECT_NE(why.find("max_linear"), std::string::npos);
  p = SafetyParams();
  p.max_load = 20.0;  // less than a lean
  EXPECT_FALSE(s.configure(p, &why));
  EXPECT_NE(why.find("max_load"), std::string::npos);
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
  // back to one: a second commander latches, so the walker stays still until armed again, then from rest
  const SafetyOutput after = r.sup.step(healthy(r.t), kDt);
  EXPECT_EQ(after.rule, SafetyRule::Disarmed);
  EXPECT_EQ(after.latched, "bad_command: more than one commander");
  ASSERT_TRUE(armAt(r.sup, r.t));
  r.t += kDt;
  const SafetyOutput resumed = r.sup.step(healthy(r.t), kDt);
  EXPECT_EQ(resumed.rule, SafetyRule::Ok);
  EXPECT_LE(resumed.linear, 0.8 * kDt + 1e-9);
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
      {"max_push", [](SafetyParams& x) { x.max_push += 5.0; }},
      {"max_load", [](SafetyParams& x) { x.max_load += 10.0; }},
      {"max_load_rate", [](SafetyParams& x) { x.max_load_rate += 100.0; }},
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

// A stall of this stage is excused in an input's age up to one control period; a stall up to max_stall (0.1 s)
// is not a fault, and a longer one is, which disarms: after a 130 ms stall the walker stops until armed again. A
// negative or non-finite lateness is no lateness.
TEST(Safety, AStallIsExcusedUpToOnePeriodAndALongerOneDisarms) {
  Rig r;
  r.drive(3.0);
  SafetyInputs s = healthy(r.t);
  s.handle_time = s.cmd_time = s.base_time = s.ft_healthy_time = s.vision_time = r.t - 0.115;
  s.lateness = 0.019;  // a tick 19 ms late: the 115 ms old sample is 96 ms old on the stage's own time
  EXPECT_EQ(r.sup.step(s, kDt).rule, SafetyRule::Ok);
  for (double bad : {0.0, -1.0, std::nan("")}) {
    Rig q;
    q.drive(3.0);
    SafetyInputs x = healthy(q.t);
    x.handle_time = x.cmd_time = x.base_time = x.ft_healthy_time = x.vision_time = q.t - 0.115;
    x.lateness = bad;
    EXPECT_EQ(q.sup.step(x, kDt).rule, SafetyRule::FtStale) << bad;
  }
  // an input from after now (a clock that went back) stays stale whatever the lateness
  {
    Rig q;
    q.drive(3.0);
    SafetyInputs x = healthy(q.t);
    x.handle_time = q.t + 0.05;
    x.lateness = 0.01;
    EXPECT_EQ(q.sup.step(x, kDt).rule, SafetyRule::FtStale);
  }
  // a 73 ms stall (seen beside two busy loops): not a fault, and only one period of it excused, so a sample from
  // 115 ms before is stale, one from 95 ms before is not
  {
    Rig q;
    q.drive(3.0);
    SafetyInputs x = healthy(q.t);
    x.lateness = 0.073;
    x.handle_time = x.cmd_time = q.t - 0.095;
    SafetyOutput o = q.sup.step(x, kDt);
    EXPECT_EQ(o.rule, SafetyRule::Ok);
    EXPECT_TRUE(o.armed);
    Rig u;
    u.drive(3.0);
    x = healthy(u.t);
    x.lateness = 0.073;
    x.handle_time = u.t - 0.125;  // 105 ms with 20 excused: past ft_timeout
    o = u.sup.step(x, kDt);
    EXPECT_FALSE(o.armed);
    EXPECT_EQ(o.latched.rfind("ft_stale", 0), 0u) << o.latched;
  }
  // a 130 ms stall, past max_stall: the stall itself disarms, whatever the inputs
  s = healthy(r.t);
  s.lateness = 0.13;
  const SafetyOutput out = r.sup.step(s, kDt);
  EXPECT_FALSE(out.armed);
  EXPECT_EQ(out.rule, SafetyRule::Disarmed);
  EXPECT_NE(out.latched.find("stall"), std::string::npos) << out.latched;
  EXPECT_LT(out.linear, 0.5);  // braking, through the fault deceleration
  r.t += kDt;
  EXPECT_EQ(r.sup.step(healthy(r.t), kDt).rule, SafetyRule::Disarmed);  // stays disarmed after it
  SafetySupervisor wide(0.01, 0.2);  // 100 Hz, a longer limit
  EXPECT_DOUBLE_EQ(wide.period(), 0.01);
  EXPECT_DOUBLE_EQ(wide.maxStall(), 0.2);
  for (const SafetySupervisor& bad : {SafetySupervisor(std::nan(""), 0.1), SafetySupervisor(0.02, 0.01),
                                      SafetySupervisor(0.02, INFINITY), SafetySupervisor(-1.0, 0.1)}) {
    EXPECT_DOUBLE_EQ(bad.period(), 0.02);
    EXPECT_DOUBLE_EQ(bad.maxStall(), 0.1);
  }
}

// Nothing moves until a person arms the walker: unarmed, a healthy command with a hand on the handle gives zero,
// and safety/state says why.
TEST(Safety, StartsDisarmedAndCommandsZeroUntilArmed) {
  SafetySupervisor sup;
  ASSERT_TRUE(sup.configure(SafetyParams(), nullptr));
  EXPECT_FALSE(sup.armed());
  SafetyOutput out;
  for (double t = 0; t < 3.0; t += kDt) out = sup.step(healthy(t), kDt);
  EXPECT_EQ(out.rule, SafetyRule::Disarmed);
  EXPECT_EQ(out.linear, 0.0);
  EXPECT_EQ(out.angular, 0.0);
  EXPECT_FALSE(out.armed);
  EXPECT_EQ(out.latched, "");
  EXPECT_NE(out.reason.find("safety/arm"), std::string::npos) << out.reason;
}

// Each arming condition, broken alone, refuses the arming and is named in the answer; all together arm.
TEST(Safety, ArmingNamesEachConditionThatFails) {
  struct Case { const char* name; std::function<void(SafetyInputs&, ArmRequest&)> spoil; };
  const Case cases[] = {
      {"estop", [](SafetyInputs& s, ArmRequest&) { s.estop = true; }},
      {"ft_healthy", [](SafetyInputs& s, ArmRequest&) { s.ft_healthy = false; }},
      {"ft_fresh", [](SafetyInputs& s, ArmRequest&) { s.handle_time = s.now - 1.0; }},
      {"tared", [](SafetyInputs& s, ArmRequest&) { s.tared = false; }},
      {"handle_released", [](SafetyInputs& s, ArmRequest&) { s.contact = Contact::Held; }},
      {"handle_released", [](SafetyInputs& s, ArmRequest&) { s.contact = Contact::Doubtful; }},
      {"base_ready", [](SafetyInputs& s, ArmRequest&) { s.base_healthy = false; }},
      {"base_link", [](SafetyInputs&, ArmRequest& r) { r.base_link_ok = false; r.base_link = "unix:ranger, expected socketcan:can0"; }},
      {"working_side", [](SafetyInputs&, ArmRequest& r) { r.side_ok = false; r.side = "left, profile right"; }},
      {"commanding", [](SafetyInputs& s, ArmRequest&) { s.cmd_time = -1; }},
      {"one_commander", [](SafetyInputs& s, ArmRequest&) { s.commanders = 2; }},
      {"no_overload", [](SafetyInputs& s, ArmRequest&) { s.vertical_load = 400.0; }},
  };
  for (const Case& c : cases) {
    SafetySupervisor sup;
    ASSERT_TRUE(sup.configure(SafetyParams(), nullptr));
    SafetyInputs s = healthy(1.0);
    s.contact = Contact::Released;
    s.push_force = 0.0;
    ArmRequest r = fine();
    c.spoil(s, r);
    std::string answer;
    EXPECT_FALSE(sup.arm(s, r, &answer)) << c.name;
    EXPECT_FALSE(sup.armed());
    EXPECT_EQ(answer.rfind("not armed: ", 0), 0u) << answer;
    EXPECT_NE(answer.find(std::string(c.name) + ": "), std::string::npos) << c.name << " not named in: " << answer;
    if (std::string(c.name) == "base_link") {
      EXPECT_NE(answer.find("expected socketcan:can0"), std::string::npos);
    }
  }
  SafetySupervisor unconfigured;
  std::string answer;
  EXPECT_FALSE(armAt(unconfigured, 1.0, &answer));
  EXPECT_NE(answer.find("configured: "), std::string::npos) << answer;
  // and every condition is listed, with a detail, for preflight
  SafetySupervisor sup;
  ASSERT_TRUE(sup.configure(SafetyParams(), nullptr));
  SafetyInputs s = healthy(1.0);
  s.contact = Contact::Released;
  const std::vector<ArmCondition> all = sup.armingConditions(s, fine());
  EXPECT_EQ(all.size(), 12u);
  for (const ArmCondition& c : all) {
    EXPECT_TRUE(c.ok) << c.name << ": " << c.detail;
    EXPECT_FALSE(c.detail.empty()) << c.name;
  }
  EXPECT_TRUE(sup.arm(s, fine(), &answer)) << answer;
  EXPECT_EQ(answer, "armed");
}

// The latching table: a latching fault, once cleared, leaves the walker disarmed (zero) until it is armed again,
// and names itself; the hand's rules and vision resume without it.
TEST(Safety, LatchingFaultsStayStoppedUntilReArmed) {
  const std::pair<SafetyRule, std::function<void(SafetyInputs&)>> latching[] = {
      {SafetyRule::EStop, [](SafetyInputs& s) { s.estop = true; }},
      {SafetyRule::BaseFault, [](SafetyInputs& s) { s.base_healthy = false; }},
      {SafetyRule::FtStale, [](SafetyInputs& s) { s.handle_time = s.now - 0.5; }},
      {SafetyRule::FtUnhealthy, [](SafetyInputs& s) { s.ft_healthy = false; }},
      {SafetyRule::Overload, [](SafetyInputs& s) { s.push_force = 90.0; }},
      {SafetyRule::BadCommand, [](SafetyInputs& s) { s.cmd_linear = std::nan(""); }},
      {SafetyRule::BadCommand, [](SafetyInputs& s) { s.commanders = 2; }},
  };
  for (const auto& f : latching) {
    Rig r;
    r.drive(3.0);
    const SafetyOutput during = r.drive(0.5, f.second);
    EXPECT_EQ(during.rule, f.first) << safetyRuleName(f.first);
    EXPECT_FALSE(during.armed);
    EXPECT_TRUE(latches(f.first));
    // cleared, with the hand still pushing and the controller still commanding: nothing moves for 3 s
    SafetyOutput after = r.drive(3.0);
    EXPECT_EQ(after.rule, SafetyRule::Disarmed) << safetyRuleName(f.first);
    EXPECT_EQ(after.linear, 0.0) << safetyRuleName(f.first);
    EXPECT_EQ(after.angular, 0.0) << safetyRuleName(f.first);
    EXPECT_EQ(after.latched.rfind(safetyRuleName(f.first), 0), 0u) << after.latched;
    EXPECT_NE(after.reason.find("re-arm"), std::string::npos) << after.reason;
    // re-armed (hands off), then the hand grips: from rest
    ASSERT_TRUE(armAt(r.sup, r.t));
    const SafetyOutput resumed = r.sup.step(healthy(r.t + kDt), kDt);
    EXPECT_EQ(resumed.rule, SafetyRule::Ok) << safetyRuleName(f.first);
    EXPECT_LE(resumed.linear, 0.8 * kDt + 1e-9);
    EXPECT_EQ(resumed.latched, "");
  }
  for (SafetyRule r : {SafetyRule::NoHand, SafetyRule::ContactDoubtful, SafetyRule::VisionDegraded, SafetyRule::Ok,
                       SafetyRule::Disarmed})
    EXPECT_FALSE(latches(r)) << safetyRuleName(r);
  // the hand letting go and gripping again resumes without re-arming
  Rig r;
  r.drive(3.0);
  r.drive(1.0, [](SafetyInputs& s) { s.contact = Contact::Released; s.push_force = 0.0; });
  const SafetyOutput back = r.drive(3.0);
  EXPECT_EQ(back.rule, SafetyRule::Ok);
  EXPECT_TRUE(back.armed);
  EXPECT_NEAR(back.linear, 0.5, 1e-9);
}

// A fall onto the handle or a shove: the push, the load or the load's rise past its limit brakes to zero through
// the fault deceleration and latches.
TEST(Safety, OverloadBrakesThroughTheFaultDecelerationAndLatches) {
  const std::function<void(SafetyInputs&)> overloads[] = {
      [](SafetyInputs& s) { s.push_force = 61.0; },
      [](SafetyInputs& s) { s.vertical_load = 260.0; },
      [](SafetyInputs& s) { s.load_rate = 1500.0; },
  };
  for (const auto& o : overloads) {
    Rig r;
    r.drive(3.0, [](SafetyInputs& s) { s.cmd_linear = 0.6; s.cmd_angular = 60 * kDeg; });
    SafetyInputs s = healthy(r.t, 0.6, 60);
    o(s);
    const SafetyOutput first = r.sup.step(s, kDt);
    EXPECT_EQ(first.rule, SafetyRule::Overload) << first.reason;
    EXPECT_NEAR(first.linear, 0.6 - SafetyParams().fault_linear_decel * kDt, 1e-9);  // braking, not accelerating
    SafetyRule rule;
    EXPECT_LE(r.timeToZero(o, &rule), 0.6 / SafetyParams().fault_linear_decel + kDt);
    EXPECT_FALSE(r.sup.armed());
    EXPECT_NE(r.sup.step(healthy(r.t + kDt), kDt).latched.find("overload"), std::string::npos);
  }
  // the ordinary walking push and lean do not come near
  Rig r;
  const SafetyOutput walking = r.drive(5.0, [](SafetyInputs& s) {
    s.push_force = 30.0;
    s.vertical_load = 40.0;
    s.load_rate = 60.0;
  });
  EXPECT_EQ(walking.rule, SafetyRule::Ok);
  EXPECT_TRUE(walking.armed);
}

// The load's rise: a step counts whole within the window, a steady lean or a slow one does not, and bad samples
// or time going back start over.
TEST(LoadRise, AStepShowsAtOnceAndASlowLeanDoesNot) {
  LoadRise rise(0.05);
  double rate = 0.0;
  for (int i = 0; i <= 100; ++i) rate = rise.update(20.0 + 60.0 * i / 100.0, i * 0.01);  // 60 N over 1 s
  EXPECT_NEAR(rate, 60.0, 1.0);
  rate = rise.update(300.0, 1.01);  // a fall: +220 N at once
  EXPECT_NEAR(rate, (300.0 - 77.4) / 0.05, 20.0);
  EXPECT_GT(rate, SafetyParams().max_load_rate);
  EXPECT_EQ(rise.update(std::nan(""), 1.02), 0.0);
  rise.update(300.0, 1.03);
  EXPECT_EQ(rise.update(100.0, 0.5), 0.0);  // time went back: no rise measured across it
  EXPECT_EQ(rise.update(90.0, 0.51), 0.0);  // a falling load is no rise
}

// A restart of the F/T stream voids the tare, and with it the arming.
TEST(Safety, ATareLostWithTheStreamDisarms) {
  Rig r;
  r.drive(2.0);
  const SafetyOutput out = r.drive(0.1, [](SafetyInputs& s) { s.tared = false; });
  EXPECT_EQ(out.rule, SafetyRule::Disarmed);
  EXPECT_NE(out.latched.find("tare lost"), std::string::npos) << out.latched;
  std::string answer;
  SafetyInputs s = healthy(r.t);
  s.contact = Contact::Released;
  s.tared = false;
  EXPECT_FALSE(r.sup.arm(s, fine(), &answer));
  EXPECT_NE(answer.find("tared: "), std::string::npos);
}

// safety/disarm: at once, through the fault deceleration, and not a latched fault.
TEST(Safety, DisarmOnRequestStops) {
  Rig r;
  r.drive(3.0);
  r.sup.disarm("operator (safety/disarm)");
  const SafetyOutput out = r.sup.step(healthy(r.t), kDt);
  EXPECT_EQ(out.rule, SafetyRule::Disarmed);
  EXPECT_NEAR(out.linear, 0.5 - SafetyParams().fault_linear_decel * kDt, 1e-9);
  EXPECT_EQ(out.latched, "");
  EXPECT_NE(out.reason.find("operator"), std::string::npos) << out.reason;
}
