#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "fuzzy_walker/core/control/admittance_law.h"
#include "fuzzy_walker/core/control/fuzzy_law.h"
#include "fuzzy_walker/core/control/user_profile.h"
#include "fuzzy_walker/core/control/walker_controller.h"

using namespace fuzzy_walker::core;

namespace {
constexpr double kRadToDeg = 180.0 / M_PI;  // the fuzzy law is specified in deg/s
}

namespace {
FuzzySystem paperSystem() {
  UserProfile p;
  paperProfile(5, &p);
  return makeSystem(p);
}
std::shared_ptr<FuzzyLaw> fuzzyLaw(const FuzzySystem& fis = paperSystem(), double turn_time_constant = 0.0) {
  auto law = std::make_shared<FuzzyLaw>();
  FuzzyLawParams p;
  p.fis = fis;
  p.turn_time_constant = turn_time_constant;
  std::string why;
  EXPECT_TRUE(law->configure(p, &why)) << why;
  return law;
}
std::shared_ptr<AdmittanceLaw> admittanceLaw() { return std::make_shared<AdmittanceLaw>(); }
WalkerController make(std::shared_ptr<SteeringLaw> law, const WalkerControllerParams& params = WalkerControllerParams()) {
  WalkerController c;
  std::string why;
  EXPECT_TRUE(c.configure(params, &why)) << why;
  c.setLaw(std::move(law));
  return c;
}

// an input with the hand on the handle
ControlInput held(bool handle_valid, double push, double torque, bool angle_valid, double angle) {
  ControlInput in;
  in.handle_valid = handle_valid;
  in.push_force = push;
  in.yaw_torque = torque;
  in.angle_valid = angle_valid;
  in.angle_deg = angle;
  in.contact = Contact::Held;
  return in;
}

ControlOutput run(WalkerController& c, const ControlInput& in, double seconds, double dt = 0.02) {
  ControlOutput out;
  for (double t = 0; t < seconds; t += dt) out = c.step(in, dt);
  return out;
}
}  // namespace

TEST(WalkerController, PushGivesAdmittanceSpeed) {
  WalkerController c = make(fuzzyLaw());
  ControlInput in = held(true, 16.0, 1.0, true, 27.17);  // 16 N push, straight posture
  const ControlOutput out = run(c, in, 5.0);
  EXPECT_NEAR(out.linear, 16.0 / 32.0, 1e-6);  // DC gain 1/k_l
  EXPECT_NEAR(out.angular * kRadToDeg, 0.0, 1.0);
}

TEST(WalkerController, FuzzyTurnsWithPosture) {
  WalkerController c = make(fuzzyLaw());
  EXPECT_GT(run(c, held(true, 16.0, 6.0, true, 39.06), 1.0).angular * kRadToDeg, 80.0);
  EXPECT_LT(run(c, held(true, 16.0, -4.0, true, 20.34), 1.0).angular * kRadToDeg, -80.0);
  // push-induced torque with a straight posture does not turn
  EXPECT_NEAR(run(c, held(true, 16.0, 6.0, true, 27.17), 1.0).angular * kRadToDeg, 0.0, 5.0);
}

TEST(WalkerController, AdmittanceTurnsWithTorqueOnly) {
  WalkerController c = make(admittanceLaw());
  const ControlOutput out = run(c, held(true, 16.0, 3.0, false, 0.0), 30.0);
  EXPECT_NEAR(out.angular, 3.0 / 6.0, 1e-3 / kRadToDeg);  // DC gain 1/k_a [rad/s per N m]
}

TEST(WalkerController, LimitsAndLiveSwitch) {
  WalkerController c = make(admittanceLaw());
  ControlOutput out = run(c, held(true, 200.0, 100.0, true, 27.0), 5.0);
  EXPECT_DOUBLE_EQ(out.linear, 0.6);
  EXPECT_NEAR(out.angular * kRadToDeg, 90.0, 1e-9);
  EXPECT_FALSE(out.note.empty());
  out = run(c, held(true, -200.0, -100.0, true, 27.0), 5.0);
  EXPECT_DOUBLE_EQ(out.linear, -0.1);
  EXPECT_NEAR(out.angular * kRadToDeg, -90.0, 1e-9);
  c.setLaw(fuzzyLaw());
  out = run(c, held(true, 16.0, 1.0, true, 27.17), 1.0);
  EXPECT_NEAR(out.angular * kRadToDeg, 0.0, 1.0);
  EXPECT_STREQ(c.law()->name(), "fuzzy");
}

TEST(WalkerController, BadInputStopsAndNeverNaN) {
  WalkerController c = make(fuzzyLaw());
  run(c, held(true, 16.0, 6.0, true, 39.06), 2.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ControlOutput out = c.step(held(true, nan, 1.0, true, 30.0), 0.02);
  EXPECT_EQ(out.linear, 0.0);
  EXPECT_EQ(out.angular, 0.0);
  out = c.step(held(false, 16.0, 1.0, true, 30.0), 0.02);
  EXPECT_EQ(out.linear, 0.0);
  // after a stop motion resumes from rest, not from the old state
  out = c.step(held(true, 16.0, 1.0, true, 27.17), 0.02);
  EXPECT_LT(out.linear, 0.05);
  // invalid or NaN angle: straight only
  out = run(c, held(true, 16.0, 6.0, false, 39.06), 1.0);
  EXPECT_EQ(out.angular, 0.0);
  out = run(c, held(true, 16.0, 6.0, true, nan), 1.0);
  EXPECT_EQ(out.angular, 0.0);
  EXPECT_TRUE(std::isfinite(c.step(held(true, 16.0, 1.0, true, 27.0), nan).linear));
}

// The controller and the supervisor agree: a doubtful contact ends the turn (not the last fuzzy value) and the
// speed, and the laws restart from rest once the hand holds again; each such reset is counted.
TEST(WalkerController, ContactNotHeldCommandsZeroAndResetsTheLaws) {
  for (bool admittance : {false, true}) {
    WalkerController c = admittance ? make(admittanceLaw()) : make(fuzzyLaw());
    ControlOutput out = run(c, held(true, 16.0, 6.0, true, 39.06), 2.0);
    ASSERT_GT(out.angular * kRadToDeg, 20.0) << c.law()->name();
    EXPECT_EQ(c.resets(), 0u);
    for (Contact k : {Contact::Doubtful, Contact::Released}) {
      ControlInput in = held(true, 16.0, 6.0, true, 39.06);
      in.contact = k;
      out = c.step(in, 0.02);
      EXPECT_EQ(out.linear, 0.0) << contactName(k);
      EXPECT_EQ(out.angular, 0.0) << contactName(k);
      EXPECT_FALSE(out.note.empty());
    }
    EXPECT_EQ(c.resets(), 1u);  // one reset for the loss, not one per period
    out = c.step(held(true, 16.0, 6.0, true, 39.06), 0.02);
    EXPECT_LT(out.linear, 0.05);  // from rest
    // the admittance turn too; the fuzzy law is a static map, and the supervisor's acceleration limit ramps it
    if (admittance) {
      EXPECT_LT(std::fabs(out.angular) * kRadToDeg, 20.0);
    }
  }
}

// A gap the nodelet still calls fresh keeps the laws' state: only a stale input resets them.
TEST(WalkerController, StateKeptWhileInputValidAndCountedWhenStale) {
  WalkerController c = make(admittanceLaw());
  run(c, held(true, 16.0, 3.0, true, 27.17), 3.0);
  const ControlOutput before = c.step(held(true, 16.0, 3.0, true, 27.17), 0.02);
  const ControlOutput after_gap = c.step(held(true, 16.0, 3.0, true, 27.17), 0.09);  // one 90 ms period
  EXPECT_NEAR(after_gap.angular, before.angular, 0.02 * std::fabs(before.angular));
  EXPECT_EQ(c.resets(), 0u);
  c.step(held(false, 16.0, 3.0, true, 27.17), 0.02);
  c.step(held(false, 16.0, 3.0, true, 27.17), 0.02);
  EXPECT_EQ(c.resets(), 1u);
}

TEST(WalkerController, RefusesBadParameters) {
  WalkerController c = make(fuzzyLaw());
  WalkerControllerParams bad;
  bad.torque_window = 0;
  std::string why;
  EXPECT_FALSE(c.configure(bad, &why));
  EXPECT_NE(why.find("torque_window"), std::string::npos);
  bad = WalkerControllerParams();
  bad.linear.damping = -1;
  EXPECT_FALSE(c.configure(bad, &why));
  bad = WalkerControllerParams();
  bad.max_linear = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(c.configure(bad, &why));
  // each law refuses its own bad parameters and keeps the previous ones
  FuzzyLaw fuzzy;
  FuzzyLawParams fp;
  fp.fis = paperSystem();
  ASSERT_TRUE(fuzzy.configure(fp, &why)) << why;
  fp.fis.angle[LOW].center = 99;
  EXPECT_FALSE(fuzzy.configure(fp, &why));
  EXPECT_DOUBLE_EQ(fuzzy.engine().system().angle[LOW].center, 20.34);  // previous system in force
  AdmittanceLaw adm;
  EXPECT_FALSE(adm.configure(AdmittanceParams{0.75, -1.0, 6.0}, &why));
  EXPECT_NE(why.find("angular admittance"), std::string::npos) << why;
  EXPECT_DOUBLE_EQ(adm.params().damping, 6.0);
  EXPECT_EQ(makeSteeringLaw("pid", SteeringContext()), nullptr);
}

// The registry: both laws by name; a law reads its own keys from a ParamSource and names the first one missing.
TEST(SteeringLaw, RegistryMakesTheLawsByNameAndEachReadsItsOwnKeys) {
  const std::vector<std::string> names = steeringLawNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "fuzzy"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "admittance"), names.end());
  EXPECT_FALSE(registerSteeringLaw("fuzzy", [](const SteeringContext&) { return std::unique_ptr<SteeringLaw>(); }));
  std::unique_ptr<SteeringLaw> law = makeSteeringLaw("admittance", SteeringContext());
  ASSERT_NE(law, nullptr);
  EXPECT_STREQ(law->name(), "admittance");
  MapParams keys;
  keys.set("angular_inertia", 0.5).set("angular_damping", 4.0);
  std::string why;
  EXPECT_FALSE(law->configure(keys, &why));
  EXPECT_EQ(why, "missing parameter angular_stiffness");
  keys.set("angular_stiffness", 2.0);
  ASSERT_TRUE(law->configure(keys, &why)) << why;
  // the admittance law's DC gain is 1 / k_a: 3 N m -> 1.5 rad/s
  WalkerController c = make(std::shared_ptr<SteeringLaw>(std::move(law)));
  EXPECT_NEAR(run(c, held(true, 16.0, 3.0, false, 0.0), 30.0).angular, 1.5, 1e-3);
  // a key of another type is missing too (the cfg's type is the contract)
  MapParams typed;
  typed.set("angular_inertia", 1).set("angular_damping", 4.0).set("angular_stiffness", 2.0);
  std::unique_ptr<SteeringLaw> other = makeSteeringLaw("admittance", SteeringContext());
  EXPECT_FALSE(other->configure(typed, &why));
  EXPECT_EQ(why, "missing parameter angular_inertia");
}

// The walker controller reads what every law shares, in the cfg's units (deg/s for the turn limit).
TEST(WalkerController, ReadsItsSharedKeys) {
  MapParams keys;
  keys.set("linear_mass", 2.0).set("linear_damping", 16.0).set("linear_stiffness", 32.0).set("torque_window", 5)
      .set("max_linear", 0.6).set("max_reverse", 0.1).set("max_angular_dps", 45.0).set("torque_source", "grip");
  WalkerControllerParams p;
  std::string why;
  ASSERT_TRUE(readWalkerControllerParams(keys, &p, &why)) << why;
  EXPECT_NEAR(p.max_angular, M_PI / 4, 1e-12);
  EXPECT_EQ(p.torque_source, TorqueSource::Grip);
  keys.set("torque_source", "wrist");
  EXPECT_FALSE(readWalkerControllerParams(keys, &p, &why));
  EXPECT_NE(why.find("torque_source"), std::string::npos) << why;
  EXPECT_EQ(p.torque_source, TorqueSource::Grip);  // untouched
}

// The torque input is the one torque_source names: with Grip, a push-induced sensor torque at the Positive
// centre but a relaxed wrist (grip torque 0) steers straight, and only the grip torque turns.
TEST(WalkerController, TorqueSourceSelectsTheTorqueTheLawReads) {
  UserProfile p;
  paperProfile(5, &p);
  p.torque_negative = {-2.0, 0.7};
  p.torque_neutral = {0.0, 0.7};
  p.torque_positive = {2.0, 0.7};
  WalkerControllerParams params;
  WalkerController sensor = make(fuzzyLaw(makeSystem(p)), params);
  params.torque_source = TorqueSource::Grip;
  WalkerController grip = make(fuzzyLaw(makeSystem(p)), params);
  std::string why;

  ControlInput relaxed = held(true, 16.0, 4.8, true, 39.06);  // High posture, 0.3 m x 16 N on the sensor
  relaxed.grip_torque = 0.0;
  EXPECT_GT(run(sensor, relaxed, 1.0).angular * kRadToDeg, 80.0);  // the sensor reads the push as Positive
  const ControlOutput g = run(grip, relaxed, 1.0);
  EXPECT_NEAR(g.torque_filtered, 0.0, 1e-12);
  EXPECT_NEAR(g.angular * kRadToDeg, 45.0, 5.0);  // High x Neutral: Gentle Left, the posture alone

  ControlInput twist = relaxed;
  twist.grip_torque = 2.0;
  EXPECT_GT(run(grip, twist, 1.0).angular * kRadToDeg, 80.0);  // High x Positive: Sharp Left
  // a non-finite grip torque is bad input only for the source that reads it
  ControlInput nan_grip = relaxed;
  nan_grip.grip_torque = std::nan("");
  EXPECT_EQ(run(grip, nan_grip, 0.1).linear, 0.0);
  EXPECT_EQ(run(grip, nan_grip, 0.1).note, "no handle input");
  EXPECT_GT(run(sensor, nan_grip, 0.5).linear, 0.0);

  EXPECT_STREQ(torqueSourceName(TorqueSource::Grip), "grip");
  TorqueSource s;
  EXPECT_TRUE(parseTorqueSource("sensor", &s));
  EXPECT_EQ(s, TorqueSource::Sensor);
  EXPECT_FALSE(parseTorqueSource("Grip", &s));
  params.torque_source = static_cast<TorqueSource>(-1);
  EXPECT_FALSE(grip.configure(params, &why));
  EXPECT_NE(why.find("torque_source"), std::string::npos) << why;
}

// turn_time_constant: 0 (the paper) passes the fuzzy turn rate through; T > 0 follows it first-order, 63 %
// after T; losing the abduction is straight at once; an absurd value is refused.
TEST(WalkerController, TurnSmoothingIsFirstOrderAndOffForThePaper) {
  const ControlInput left = held(true, 16.0, 6.0, true, 39.06);  // High x Positive: Sharp Left
  WalkerController paper = make(fuzzyLaw());
  const double target = paper.step(left, 0.02).angular;  // the law's output at once
  ASSERT_GT(target * kRadToDeg, 80.0);
  std::shared_ptr<FuzzyLaw> law = fuzzyLaw(paperSystem(), 0.3);
  WalkerController smooth = make(law);
  std::string why;
  double w = 0.0;
  for (int k = 0; k < 15; ++k) w = smooth.step(left, 0.02).angular;  // 0.3 s
  EXPECT_NEAR(w / target, 1.0 - std::exp(-1.0), 0.02);
  for (int k = 0; k < 150; ++k) w = smooth.step(left, 0.02).angular;
  EXPECT_NEAR(w, target, 1e-3 * target);
  ControlInput blind = left;
  blind.angle_valid = false;
  EXPECT_DOUBLE_EQ(smooth.step(blind, 0.02).angular, 0.0);
  FuzzyLawParams p = law->params();
  for (double bad : {-0.1, 11.0, static_cast<double>(NAN)}) {
    p.turn_time_constant = bad;
    EXPECT_FALSE(law->configure(p, &why)) << bad;
    EXPECT_NE(why.find("turn_time_constant"), std::string::npos);
  }
}
