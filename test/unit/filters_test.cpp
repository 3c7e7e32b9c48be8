#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fuzzy_walker/core/filters.h"

using namespace fuzzy_walker::core;

TEST(MovingAverage, WindowMean) {
  MovingAverage ma(3);
  EXPECT_FALSE(ma.valid());
  EXPECT_EQ(ma.value(), 0.0);
  ma.add(1.0);
  EXPECT_DOUBLE_EQ(ma.value(), 1.0);
  ma.add(2.0);
  EXPECT_DOUBLE_EQ(ma.value(), 1.5);
  ma.add(3.0);
  EXPECT_DOUBLE_EQ(ma.value(), 2.0);
  ma.add(10.0);  // 1 leaves the window
  EXPECT_DOUBLE_EQ(ma.value(), 5.0);
  EXPECT_EQ(ma.count(), 3u);
}

TEST(MovingAverage, PaperWindowMatchesBruteForce) {
  MovingAverage ma(60);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(20.0, 5.0);
  std::vector<double> xs;
  for (int i = 0; i < 500; ++i) {
    xs.push_back(n(rng));
    ma.add(xs.back());
    double sum = 0;
    const int lo = std::max(0, i - 59);
    for (int j = lo; j <= i; ++j) sum += xs[j];
    ASSERT_NEAR(ma.value(), sum / (i - lo + 1), 1e-12);
  }
}

TEST(MovingAverage, NonFiniteIgnoredAndReset) {
  MovingAverage ma(4);
  ma.add(2.0);
  EXPECT_FALSE(ma.add(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(ma.add(std::numeric_limits<double>::infinity()));
  EXPECT_DOUBLE_EQ(ma.value(), 2.0);
  EXPECT_EQ(ma.count(), 1u);
  ma.reset();
  EXPECT_FALSE(ma.valid());
  ma.setWindow(0);  // clamped to 1
  EXPECT_EQ(ma.window(), 1u);
  ma.add(5.0);
  ma.add(7.0);
  EXPECT_DOUBLE_EQ(ma.value(), 7.0);
}

TEST(MovingAverage, NoDriftOverLongRuns) {
  // a large offset with tiny variations: a naive running sum loses the small values after millions of updates
  MovingAverage ma(60);
  for (int i = 0; i < 2000000; ++i) ma.add((i % 2 ? 1e9 : -1e9) + 1e-3 * (i % 7));
  for (int i = 0; i < 60; ++i) ma.add(0.25);
  EXPECT_NEAR(ma.value(), 0.25, 1e-9);
}

TEST(LowPass, StepResponseIsExact) {
  const double fc = 2.0, dt = 0.02;
  LowPass lp(fc);
  lp.update(0.0, dt);
  double t = 0.0;
  for (int i = 0; i < 100; ++i) {
    lp.update(1.0, dt);
    t += dt;
    ASSERT_NEAR(lp.value(), 1.0 - std::exp(-2.0 * M_PI * fc * t), 1e-12);
  }
}

TEST(LowPass, VariableDtEqualsOneLongStep) {
  LowPass a(3.0), b(3.0);
  a.update(0.0, 0.01);
  b.update(0.0, 0.01);
  for (double dt : {0.003, 0.011, 0.0007, 0.02}) a.update(1.0, dt);
  b.update(1.0, 0.003 + 0.011 + 0.0007 + 0.02);
  EXPECT_NEAR(a.value(), b.value(), 1e-12);
}

TEST(LowPass, BadInputHolds) {
  LowPass lp(1.0);
  EXPECT_FALSE(lp.valid());
  lp.update(std::numeric_limits<double>::quiet_NaN(), 0.01);
  EXPECT_FALSE(lp.valid());
  lp.update(4.0, 0.01);
  EXPECT_DOUBLE_EQ(lp.value(), 4.0);
  EXPECT_DOUBLE_EQ(lp.update(100.0, std::numeric_limits<double>::quiet_NaN()), 4.0);
  EXPECT_DOUBLE_EQ(lp.update(100.0, -0.01), 4.0);
  EXPECT_DOUBLE_EQ(lp.update(100.0, 0.0), 4.0);
  EXPECT_DOUBLE_EQ(lp.update(std::numeric_limits<double>::infinity(), 0.01), 4.0);
  EXPECT_FALSE(lp.setCutoff(0.0));
  EXPECT_FALSE(lp.setCutoff(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_DOUBLE_EQ(lp.cutoff(), 1.0);
  lp.reset();
  EXPECT_FALSE(lp.valid());
}
