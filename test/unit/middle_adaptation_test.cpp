#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fuzzy_walker/core/control/middle_adaptation.h"
#include "fuzzy_walker/core/control/user_profile.h"
#include "fuzzy_walker/core/control/fuzzy_law.h"
#include "fuzzy_walker/core/control/walker_controller.h"

using namespace fuzzy_walker::core;

namespace {
constexpr double kDt = 0.02;  // [s] one control period at 50 Hz

// paper user 5: Low 20.34, Middle 27.17, High 39.06 deg
FuzzySystem user5() {
  UserProfile p;
  paperProfile(5, &p);
  return makeSystem(p);
}

MiddleAdaptationParams on() {
  MiddleAdaptationParams p;
  p.enabled = true;
  p.time_constant = 10.0;
  p.max_offset = 5.0;
  return p;
}

// seconds of walking at `angle` with `push` and `turn` [deg/s]
double walk(MiddleAdaptation& a, const FuzzySystem& f, double angle, double seconds, double push = 16.0,
            double turn = 0.0) {
  for (double t = 0; t < seconds; t += kDt) a.step(f.angle, angle, push, turn, kDt);
  return a.centre();
}
}  // namespace

TEST(MiddleAdaptation, OffByDefaultKeepsTheCalibratedCentre) {
  const FuzzySystem f = user5();
  MiddleAdaptation a;
  a.configure(MiddleAdaptationParams(), f.angle[MIDDLE].center);
  EXPECT_DOUBLE_EQ(walk(a, f, 30.0, 120.0), f.angle[MIDDLE].center);
  EXPECT_FALSE(a.learning());
}

TEST(MiddleAdaptation, FollowsTheStraightPostureWithItsTimeConstant) {
  const FuzzySystem f = user5();
  const double cal = f.angle[MIDDLE].center;
  MiddleAdaptation a;
  a.configure(on(), cal);
  // 1 s hold, then tau = 10 s: after 1 + 10 s, 63 % of the 3 deg
  EXPECT_NEAR(walk(a, f, cal + 3.0, 11.0) - cal, 3.0 * (1.0 - std::exp(-1.0)), 0.05);
  EXPECT_TRUE(a.learning());
  EXPECT_NEAR(walk(a, f, cal + 3.0, 60.0) - cal, 3.0, 0.01);
  a.reset();
  EXPECT_DOUBLE_EQ(a.centre(), cal);
}

TEST(MiddleAdaptation, StaysWithinItsBound) {
  const FuzzySystem f = user5();
  const double cal = f.angle[MIDDLE].center;
  MiddleAdaptation a;
  MiddleAdaptationParams p = on();
  p.max_offset = 2.0;
  a.configure(p, cal);
  // a posture 3 deg below, still nearer Middle than Low: learns, but only 2 deg
  EXPECT_NEAR(walk(a, f, cal - 3.0, 120.0) - cal, -2.0, 1e-9);
  p.max_offset = 1.0;  // a tighter bound applies at once
  a.configure(p, cal);
  EXPECT_NEAR(a.offset(), -1.0, 1e-12);
}

TEST(MiddleAdaptation, LearnsOnlyFromConfidentStraightWalking) {
  const FuzzySystem f = user5();
  const double cal = f.angle[MIDDLE].center;
  MiddleAdaptation a;
  a.configure(on(), cal);
  EXPECT_DOUBLE_EQ(walk(a, f, cal + 2.0, 60.0, 16.0, 20.0), cal);  // turning
  EXPECT_DOUBLE_EQ(walk(a, f, cal + 2.0, 60.0, 2.0), cal);          // standing, no push
  EXPECT_DOUBLE_EQ(walk(a, f, f.angle[HIGH].center, 60.0), cal);    // High dominant: a turn posture
  EXPECT_DOUBLE_EQ(walk(a, f, NAN, 60.0), cal);
  a.reset();
  EXPECT_DOUBLE_EQ(walk(a, f, cal + 2.0, 0.9), cal);  // straight for less than the hold time
  // a turn rate that flickers around zero is straight on average; one that sits at +-20 deg/s alternately for
  // whole seconds is not
  a.reset();
  for (int k = 0; k < 3000; ++k) a.step(f.angle, cal + 2.0, 16.0, (k % 2 ? 20.0 : -20.0), kDt);
  EXPECT_GT(a.offset(), 1.0);
  a.reset();
  for (int k = 0; k < 3000; ++k) a.step(f.angle, cal + 2.0, 16.0, ((k / 100) % 2 ? 20.0 : -20.0), kDt);
  EXPECT_DOUBLE_EQ(a.offset(), 0.0);
  EXPECT_DOUBLE_EQ(a.step(f.angle, cal + 2.0, NAN, 0.0, kDt), 0.0);
  EXPECT_FALSE(a.learning());
}

TEST(MiddleAdaptation, ANewCalibrationOrSwitchingOffStartsOver) {
  const FuzzySystem f = user5();
  const double cal = f.angle[MIDDLE].center;
  MiddleAdaptation a;
  a.configure(on(), cal);
  walk(a, f, cal + 2.0, 60.0);
  ASSERT_GT(a.offset(), 1.9);
  MiddleAdaptationParams slower = on();
  slower.time_constant = 40.0;
  a.configure(slower, cal);  // a retune keeps what it learnt
  EXPECT_GT(a.offset(), 1.9);
  a.configure(slower, cal + 1.0);  // another calibration
  EXPECT_DOUBLE_EQ(a.offset(), 0.0);
  walk(a, f, cal + 2.0, 60.0);
  a.configure(MiddleAdaptationParams(), cal + 1.0);  // off
  EXPECT_DOUBLE_EQ(a.centre(), cal + 1.0);
}

TEST(MiddleAdaptation, AbsurdParametersAreRefused) {
  FuzzyLawParams p;
  p.fis = user5();
  FuzzyLaw c;
  std::string why;
  for (auto bad : {+[](MiddleAdaptationParams* a) { a->time_constant = 0.0; },
                   +[](MiddleAdaptationParams* a) { a->max_offset = NAN; },
                   +[](MiddleAdaptationParams* a) { a->max_turn_rate = -1.0; },
                   +[](MiddleAdaptationParams* a) { a->min_push = INFINITY; },
                   +[](MiddleAdaptationParams* a) { a->hold_time = -0.5; }}) {
    p.adaptation = MiddleAdaptationParams();
    bad(&p.adaptation);
    EXPECT_FALSE(c.configure(p, &why));
    EXPECT_NE(why.find("adaptation"), std::string::npos) << why;
  }
}

// In the controller: a posture that drifts 4 deg towards High over two minutes turns the calibrated law left by
// the end; with the adaptation on (default thresholds: tau 30 s), the Middle centre follows the drift, the walk stays
// straight, and the reported centre is the one used. A sudden 4 deg step is a turn, not a drift: it is not learnt.
TEST(MiddleAdaptation, TheControllerFollowsASlowDriftNotATurn) {
  const FuzzySystem f = user5();
  const double cal = f.angle[MIDDLE].center;
  ControlInput in;
  in.handle_valid = in.angle_valid = true;
  in.contact = Contact::Held;
  in.push_force = 16.0;
  in.yaw_torque = f.torque[NEUTRAL].center;  // no deliberate twist
  FuzzyLawParams fixed_params, p;
  fixed_params.fis = p.fis = f;
  p.adaptation.enabled = true;
  auto fixed_law = std::make_shared<FuzzyLaw>(), adapting_law = std::make_shared<FuzzyLaw>();
  std::string why;
  ASSERT_TRUE(fixed_law->configure(fixed_params, &why)) << why;
  ASSERT_TRUE(adapting_law->configure(p, &why)) << why;
  WalkerController fixed, adapting;
  ASSERT_TRUE(fixed.configure(WalkerControllerParams(), &why)) << why;
  ASSERT_TRUE(adapting.configure(WalkerControllerParams(), &why)) << why;
  fixed.setLaw(fixed_law);
  adapting.setLaw(adapting_law);
  ControlOutput a, fx;
  double worst = 0.0;  // [deg/s] the adapting law's largest turn
  for (double t = 0; t < 180.0; t += kDt) {
    in.angle_deg = cal + 4.0 * std::min(1.0, t / 120.0);
    a = adapting.step(in, kDt);
    fx = fixed.step(in, kDt);
    worst = std::max(worst, std::fabs(a.angular) * 180.0 / M_PI);
  }
  EXPECT_GT(fx.angular * 180.0 / M_PI, 15.0) << "the drifted posture should turn the calibrated law";
  EXPECT_DOUBLE_EQ(fx.steering.middle_centre_deg, cal);
  EXPECT_NEAR(a.steering.middle_centre_deg, cal + 4.0, 0.3);
  EXPECT_NEAR(a.steering.middle_centre_deg, cal + adapting_law->adaptation().offset(), 1e-3);  // the step's, before it learnt
  EXPECT_DOUBLE_EQ(adapting_law->engine().system().angle[MIDDLE].center, cal);  // the calibration itself stays
  EXPECT_LT(worst, p.adaptation.max_turn_rate);
  // a stale input resets the laws, not what the adaptation learnt; resetAdaptation() does
  ControlInput stale = in;
  stale.handle_valid = false;
  adapting.step(stale, kDt);
  EXPECT_NEAR(adapting_law->adaptation().offset(), 4.0, 0.3);
  EXPECT_NE(adapting_law->resetLearning().find("back to the calibration"), std::string::npos);
  EXPECT_DOUBLE_EQ(adapting.step(in, kDt).steering.middle_centre_deg, cal);
  // a step of the posture turns the walker, and turning is not learnt from
  auto stepped_law = std::make_shared<FuzzyLaw>();
  ASSERT_TRUE(stepped_law->configure(p, &why)) << why;
  WalkerController stepped;
  ASSERT_TRUE(stepped.configure(WalkerControllerParams(), &why)) << why;
  stepped.setLaw(stepped_law);
  for (double t = 0; t < 60.0; t += kDt) stepped.step(in, kDt);
  EXPECT_DOUBLE_EQ(stepped_law->adaptation().offset(), 0.0);
}
