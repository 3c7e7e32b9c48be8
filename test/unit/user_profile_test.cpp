#include <gtest/gtest.h>

#include "fuzzy_walker/core/user_profile.h"

using namespace fuzzy_walker::core;

TEST(UserProfile, TableOne) {
  UserProfile p;
  ASSERT_TRUE(paperProfile(5, &p));
  EXPECT_DOUBLE_EQ(p.angle_left_turn, 39.06);
  EXPECT_DOUBLE_EQ(p.angle_straight, 27.17);
  EXPECT_DOUBLE_EQ(p.angle_right_turn, 20.34);
  EXPECT_DOUBLE_EQ(p.torque_right_turn, -4.0);
  EXPECT_DOUBLE_EQ(p.torque_straight, 1.0);
  EXPECT_DOUBLE_EQ(p.torque_left_turn, 6.0);
  ASSERT_TRUE(paperProfile(1, &p));
  EXPECT_DOUBLE_EQ(p.angle_left_turn, 25.97);
  EXPECT_FALSE(paperProfile(0, &p));
  EXPECT_FALSE(paperProfile(6, &p));
}

TEST(UserProfile, DefaultWidthsAreAThirdOfTheNearestGap) {
  UserProfile p;
  ASSERT_TRUE(paperProfile(4, &p));  // R 22.92, S 24.02, L 32.27: right and straight nearly coincide
  EXPECT_NEAR(p.angle_right_width, 1.10 / 3.0, 1e-12);
  EXPECT_NEAR(p.angle_straight_width, 1.10 / 3.0, 1e-12);
  EXPECT_NEAR(p.angle_left_width, 8.25 / 3.0, 1e-12);
  EXPECT_NEAR(p.torque_straight_width, 5.0 / 3.0, 1e-12);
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
  std::swap(p.angle_left_turn, p.angle_right_turn);
  std::swap(p.angle_left_width, p.angle_right_width);
  p.side = Side::Left;
  FuzzySystem l = makeSystem(p);
  EXPECT_TRUE(validate(l).empty());
  EXPECT_DOUBLE_EQ(l.angle[HIGH].center, 39.06);
  EXPECT_EQ(l.rules, mirrorRules(paperRules()));
}
