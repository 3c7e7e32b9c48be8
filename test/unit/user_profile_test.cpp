#include <gtest/gtest.h>

#include "fuzzy_walker/core/control/user_profile.h"

using namespace fuzzy_walker::core;

TEST(UserProfile, TableOne) {
  UserProfile p;
  ASSERT_TRUE(paperProfile(5, &p));
  EXPECT_EQ(p.side, Side::Right);
  EXPECT_DOUBLE_EQ(p.angle_high.center, 39.06);   // L: a right arm abducts for a left turn
  EXPECT_DOUBLE_EQ(p.angle_middle.center, 27.17);  // S
  EXPECT_DOUBLE_EQ(p.angle_low.center, 20.34);    // R
  EXPECT_DOUBLE_EQ(p.torque_negative.center, -4.0);
  EXPECT_DOUBLE_EQ(p.torque_neutral.center, 1.0);
  EXPECT_DOUBLE_EQ(p.torque_positive.center, 6.0);
  ASSERT_TRUE(paperProfile(1, &p));
  EXPECT_DOUBLE_EQ(p.angle_high.center, 25.97);
  EXPECT_FALSE(paperProfile(0, &p));
  EXPECT_FALSE(paperProfile(6, &p));
}

TEST(UserProfile, AngleTermsStandForDirectionsByTheWorkingArm) {
  EXPECT_EQ(angleTermDirection(Side::Right, LOW), 'R');
  EXPECT_EQ(angleTermDirection(Side::Right, HIGH), 'L');
  EXPECT_EQ(angleTermDirection(Side::Left, LOW), 'L');
  EXPECT_EQ(angleTermDirection(Side::Left, HIGH), 'R');
  EXPECT_EQ(angleTermDirection(Side::Left, MIDDLE), 'S');
}

TEST(UserProfile, DefaultWidthsAreAThirdOfTheNearestGap) {
  UserProfile p;
  ASSERT_TRUE(paperProfile(4, &p));  // R 22.92, S 24.02, L 32.27: right and straight nearly coincide
  EXPECT_NEAR(p.angle_low.width, 1.10 / 3.0, 1e-12);
  EXPECT_NEAR(p.angle_middle.width, 1.10 / 3.0, 1e-12);
  EXPECT_NEAR(p.angle_high.width, 8.25 / 3.0, 1e-12);
  EXPECT_NEAR(p.torque_neutral.width, 5.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(defaultWidth(-1, -1), 1.0);
}

TEST(UserProfile, RightAndLeftSystems) {
  UserProfile p;
  ASSERT_TRUE(paperProfile(5, &p));
  FuzzySystem r = makeSystem(p);
  EXPECT_TRUE(validate(r).empty());
  EXPECT_DOUBLE_EQ(r.angle[HIGH].center, 39.06);  // right arm: abduction rises for a left turn
  EXPECT_EQ(r.rules, paperRules());
  // the same person mirrored: left arm, abduction rises for a right turn
  const UserProfile left = mirrored(p);
  EXPECT_EQ(left.side, Side::Left);
  EXPECT_DOUBLE_EQ(left.angle_high.center, 39.06);  // now the right-turn posture
  EXPECT_EQ(angleTermDirection(left.side, HIGH), 'R');
  EXPECT_DOUBLE_EQ(left.torque_negative.center, -4.0);  // the torque keeps its meaning
  FuzzySystem l = makeSystem(left);
  EXPECT_TRUE(validate(l).empty());
  EXPECT_DOUBLE_EQ(l.angle[HIGH].center, 39.06);
  EXPECT_EQ(l.rules, mirrorRules(paperRules()));
}
