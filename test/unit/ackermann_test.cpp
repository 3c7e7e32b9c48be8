#include <gtest/gtest.h>

#include <cmath>

#include "fuzzy_walker/core/base/ackermann.h"

using namespace fuzzy_walker::core;

TEST(Ackermann, GeometryMatchesTheDriverTable) {
  AckermannGeometry g;
  EXPECT_NEAR(g.minTurnRadius(), 0.47644, 2e-4);  // ranger_params.hpp min_turn_radius
  EXPECT_NEAR(g.spinRadius(), std::hypot(0.247, 0.182), 1e-12);
}

TEST(Ackermann, TurnRoundTrips) {
  AckermannGeometry g;
  const AckermannCommand c = toDoubleAckermann(0.5, 0.5, g, SpotTurnPolicy::Hold);  // R = 1 m
  EXPECT_EQ(c.mode, ranger::MODE_DUAL_ACKERMANN);
  EXPECT_DOUBLE_EQ(c.frame.linear, 0.5);
  EXPECT_NEAR(c.frame.steering, std::atan(0.247 / (1.0 - 0.182)), 1e-12);
  EXPECT_NEAR(c.achieved_omega, 0.5, 1e-12);
  EXPECT_FALSE(c.turn_limited);
  const AckermannCommand right = toDoubleAckermann(0.5, -0.5, g, SpotTurnPolicy::Hold);
  EXPECT_NEAR(right.frame.steering, -c.frame.steering, 1e-12);
  // reversing while turning CCW steers the wheels the other way
  const AckermannCommand back = toDoubleAckermann(-0.3, 0.3, g, SpotTurnPolicy::Hold);
  EXPECT_LT(back.frame.steering, 0.0);
  EXPECT_NEAR(back.achieved_omega, 0.3, 1e-12);
}

TEST(Ackermann, TightTurnsClampToTheMinimumRadius) {
  AckermannGeometry g;
  const AckermannCommand c = toDoubleAckermann(0.3, 3.0, g, SpotTurnPolicy::Hold);
  EXPECT_TRUE(c.turn_limited);
  EXPECT_NEAR(c.frame.steering, g.max_inner_angle, 1e-9);
  EXPECT_NEAR(c.achieved_omega, 0.3 / g.minTurnRadius(), 1e-9);
}

TEST(Ackermann, SpotTurnHoldOrSpinNeverNaN) {
  AckermannGeometry g;
  AckermannCommand c = toDoubleAckermann(0.0, 0.0, g, SpotTurnPolicy::Spin);  // R = 0/0 in the public driver
  EXPECT_EQ(c.frame.linear, 0.0);
  EXPECT_EQ(c.frame.steering, 0.0);
  EXPECT_FALSE(c.held);
  c = toDoubleAckermann(0.0, 0.5, g, SpotTurnPolicy::Hold);
  EXPECT_TRUE(c.held);
  EXPECT_EQ(c.mode, ranger::MODE_DUAL_ACKERMANN);
  EXPECT_EQ(c.frame.angular, 0.0);
  c = toDoubleAckermann(0.0, 9.0, g, SpotTurnPolicy::Spin, SpinBytes::AngularField);
  EXPECT_EQ(c.mode, ranger::MODE_SPIN);
  EXPECT_DOUBLE_EQ(c.frame.angular, 4.8);
  EXPECT_EQ(c.frame.lateral, 0.0);
  c = toDoubleAckermann(0.0, -0.5, g, SpotTurnPolicy::Spin, SpinBytes::LateralField);
  EXPECT_EQ(c.frame.angular, 0.0);
  EXPECT_NEAR(c.frame.lateral, -0.5 * g.spinRadius(), 1e-12);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  c = toDoubleAckermann(nan, 0.5, g, SpotTurnPolicy::Spin);
  EXPECT_EQ(c.frame.linear, 0.0);
  EXPECT_EQ(c.frame.angular, 0.0);
  EXPECT_FALSE(std::isnan(toDoubleAckermann(0.5, nan, g, SpotTurnPolicy::Hold).frame.steering));
}

TEST(Ackermann, OdometryFollowsTheClosedFormCircle) {
  AckermannGeometry g;
  const double phi = 0.3, v = 0.5;
  const double radius = (g.wheelbase / 2.0) / std::tan(phi) + g.track / 2.0;  // turn radius at the base centre
  Odometry2D odo;
  MotionState fb;
  fb.linear = v;
  fb.steering = phi;
  // the centre of the circle is at (0, R) for a left turn from the origin heading +x
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    odo.update(fb, ranger::MODE_DUAL_ACKERMANN, 0.02, g);
    worst = std::max(worst, std::fabs(std::hypot(odo.x, odo.y - radius) - radius));
  }
  EXPECT_LT(worst, 1e-4);  // 1e-4 m over 40 s and several laps
  EXPECT_NEAR(odo.omega, v / radius, 1e-12);
  Odometry2D before = odo;
  odo.update(fb, ranger::MODE_DUAL_ACKERMANN, std::numeric_limits<double>::quiet_NaN(), g);
  EXPECT_EQ(odo.x, before.x);
  fb.linear = std::numeric_limits<double>::infinity();
  odo.update(fb, ranger::MODE_DUAL_ACKERMANN, 0.02, g);
  EXPECT_EQ(odo.x, before.x);
}

TEST(Ackermann, OdometrySpinAndParallel) {
  AckermannGeometry g;
  Odometry2D odo;
  MotionState fb;
  fb.angular = 0.5;
  for (int i = 0; i < 100; ++i) odo.update(fb, ranger::MODE_SPIN, 0.01, g);
  EXPECT_NEAR(odo.yaw, 0.5, 1e-12);
  EXPECT_NEAR(odo.x, 0.0, 1e-12);
  Odometry2D slide;
  MotionState p;
  p.linear = 0.2;
  p.steering = M_PI / 2;
  for (int i = 0; i < 100; ++i) slide.update(p, ranger::MODE_PARALLEL, 0.01, g);
  EXPECT_NEAR(slide.y, 0.2, 1e-9);
  EXPECT_NEAR(slide.x, 0.0, 1e-9);
}
