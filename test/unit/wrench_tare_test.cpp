#include <gtest/gtest.h>

#include <cmath>

#include "fuzzy_walker/core/ft/wrench_tare.h"

using namespace fuzzy_walker::core;

TEST(WrenchTare, PassesReadingsThroughUntilTared) {
  WrenchTare t(3);
  Wrench6 out{};
  ASSERT_TRUE(t.apply({1, 2, 3, 0.1, 0.2, 0.3}, &out));
  EXPECT_DOUBLE_EQ(out[0], 1.0);
  EXPECT_DOUBLE_EQ(out[5], 0.3);
  std::string why;
  EXPECT_FALSE(t.tare(&why));  // 1 of 3
  EXPECT_NE(why.find("have 1"), std::string::npos) << why;
}

TEST(WrenchTare, BiasIsTheMeanOfTheLatestReadings) {
  WrenchTare t(4);
  Wrench6 out{};
  for (int k = 0; k < 10; ++k) t.apply({double(k), 0, 20, 0, 0, -1.0 + k}, &out);  // keeps k = 6..9
  ASSERT_TRUE(t.tare());
  EXPECT_DOUBLE_EQ(t.bias()[0], 7.5);
  EXPECT_DOUBLE_EQ(t.bias()[2], 20.0);
  EXPECT_DOUBLE_EQ(t.bias()[5], 6.5);
  ASSERT_TRUE(t.apply({7.5, 1, 21, 0, 0, 6.5}, &out));
  EXPECT_DOUBLE_EQ(out[0], 0.0);
  EXPECT_DOUBLE_EQ(out[1], 1.0);
  EXPECT_DOUBLE_EQ(out[2], 1.0);
  EXPECT_DOUBLE_EQ(out[5], 0.0);
  t.clearBias();
  t.apply({7.5, 1, 21, 0, 0, 6.5}, &out);
  EXPECT_DOUBLE_EQ(out[0], 7.5);
}

TEST(WrenchTare, RefusesNonFiniteReadingsAndKeepsNone) {
  WrenchTare t(2);
  Wrench6 out{9, 9, 9, 9, 9, 9};
  EXPECT_FALSE(t.apply({1, NAN, 0, 0, 0, 0}, &out));
  EXPECT_FALSE(t.apply({1, 0, 0, 0, INFINITY, 0}, &out));
  EXPECT_DOUBLE_EQ(out[0], 9.0);  // untouched
  EXPECT_EQ(t.kept(), 0u);
  t.apply({2, 0, 0, 0, 0, 0}, &out);
  t.apply({4, 0, 0, 0, 0, 0}, &out);
  ASSERT_TRUE(t.tare());
  EXPECT_DOUBLE_EQ(t.bias()[0], 3.0);  // the NaN reading did not enter the mean
}

TEST(WrenchTare, ZeroSamplesCountsAsOne) {
  WrenchTare t(0);
  EXPECT_EQ(t.samples(), 1u);
}

// A tare with a hand on the handle is refused and says so: a tremor shows as a spread, a steady push or lean as a
// bias; the previous bias stays. Within the limits it is accepted, and the spread is reported either way.
TEST(WrenchTare, RefusesATareWithAHandOnTheHandle) {
  TareLimits limits{0.5, 0.05, 10.0, 1.0};
  ASSERT_EQ(validate(limits), "");
  WrenchTare t(50);
  Wrench6 out{};
  for (int k = 0; k < 50; ++k) t.apply({0.1 * std::sin(k), 0, 2.0, 0, 0, 0.01}, &out);  // sensor noise, the bar
  std::string why;
  ASSERT_TRUE(t.tare(&why, limits)) << why;
  EXPECT_NEAR(t.bias()[2], 2.0, 1e-9);
  // a resting hand: a tremor of +-1.5 N
  for (int k = 0; k < 50; ++k) t.apply({16.0 + 1.5 * std::sin(0.7 * k), 0, -15.0, 0, 0, 0}, &out);
  EXPECT_FALSE(t.tare(&why, limits));
  EXPECT_NE(why.find("force spread"), std::string::npos) << why;
  EXPECT_GT(t.spread()[0], 0.5);
  EXPECT_NEAR(t.bias()[2], 2.0, 1e-9);  // unchanged
  // a steady synthetic push and lean: no spread, but a bias no empty handle has
  for (int k = 0; k < 50; ++k) t.apply({16.0, 0, -15.0, 0, 0, 0}, &out);
  EXPECT_FALSE(t.tare(&why, limits));
  EXPECT_NE(why.find("a load on the handle"), std::string::npos) << why;
  for (int k = 0; k < 50; ++k) t.apply({0, 0, 0, 0, 0, 2.0}, &out);
  EXPECT_FALSE(t.tare(&why, limits));
  EXPECT_NE(why.find("bias torque"), std::string::npos) << why;
  for (int k = 0; k < 50; ++k) t.apply({0, 0, 0, 0.1 * std::sin(k), 0, 0}, &out);
  EXPECT_FALSE(t.tare(&why, limits));
  EXPECT_NE(why.find("torque spread"), std::string::npos) << why;
  // without limits (the driver's own host tare of the sensor: the bar's weight is its bias) anything goes
  for (int k = 0; k < 50; ++k) t.apply({16.0, 0, -15.0, 0, 0, 0}, &out);
  EXPECT_TRUE(t.tare(&why));
  EXPECT_FALSE(validate(TareLimits{-1.0, 0, 0, 0}).empty());
  EXPECT_FALSE(validate(TareLimits{0, NAN, 0, 0}).empty());
}
