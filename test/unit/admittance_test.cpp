#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

#include "fuzzy_walker/core/control/admittance.h"

using namespace fuzzy_walker::core;

namespace {
constexpr double kRelTol = 1e-6;  // relative to the response's peak magnitude

// Closed-form responses of y'' + (b/m) y' + (k/m) y = u/m from rest.
struct Analytic {
  double m, b, k;
  double wn() const { return std::sqrt(k / m); }
  double zeta() const { return b / (2.0 * std::sqrt(k * m)); }
  // unit step in u
  double step(double t) const {
    const double z = zeta(), w = wn();
    if (std::fabs(z - 1.0) < 1e-12) return (1.0 - std::exp(-w * t) * (1.0 + w * t)) / k;
    if (z < 1.0) {
      const double wd = w * std::sqrt(1.0 - z * z);
      return (1.0 - std::exp(-z * w * t) * (std::cos(wd * t) + z / std::sqrt(1.0 - z * z) * std::sin(wd * t))) / k;
    }
    const double r1 = -z * w + w * std::sqrt(z * z - 1.0), r2 = -z * w - w * std::sqrt(z * z - 1.0);
    return (1.0 + (r2 * std::exp(r1 * t) - r1 * std::exp(r2 * t)) / (r1 - r2)) / k;
  }
  // unit impulse in u (1 N s or 1 N m s)
  double impulse(double t) const {
    const double z = zeta(), w = wn();
    if (std::fabs(z - 1.0) < 1e-12) return t * std::exp(-w * t) / m;
    if (z < 1.0) {
      const double wd = w * std::sqrt(1.0 - z * z);
      return std::exp(-z * w * t) * std::sin(wd * t) / (wd * m);
    }
    const double r1 = -z * w + w * std::sqrt(z * z - 1.0), r2 = -z * w - w * std::sqrt(z * z - 1.0);
    return (std::exp(r1 * t) - std::exp(r2 * t)) / ((r1 - r2) * m);
  }
};

const AdmittanceParams kCases[] = {
    {2.0, 16.0, 32.0},   // critically damped (the default linear law)
    {1.0, 1.2, 9.0},     // underdamped, zeta = 0.2
    {0.75, 6.0, 6.0},    // overdamped
    {0.05, 0.4, 200.0},  // stiff and fast: wn = 63 rad/s, far above the 10 Hz a 0.1 s step can resolve
};
}  // namespace

TEST(Admittance, StepMatchesAnalyticWithVariableDt) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> dts(0.0005, 0.1);
  for (const AdmittanceParams& p : kCases) {
    Analytic a{p.mass, p.damping, p.stiffness};
    Admittance adm(p);
    const double u = 20.0;
    double t = 0.0, peak = 0.0;
    std::vector<std::pair<double, double>> samples;
    while (t < 6.0) {
      const double dt = dts(rng);
      t += dt;
      samples.emplace_back(adm.step(u, dt), u * a.step(t));
      peak = std::max(peak, std::fabs(samples.back().second));
    }
    for (const auto& s : samples) ASSERT_NEAR(s.first, s.second, kRelTol * peak) << "m=" << p.mass;
    // DC gain 1/k
    for (int i = 0; i < 2000; ++i) adm.step(u, 0.05);
    EXPECT_NEAR(adm.output(), u / p.stiffness, kRelTol * u / p.stiffness);
  }
}

TEST(Admittance, ImpulseMatchesAnalytic) {
  for (const AdmittanceParams& p : kCases) {
    Analytic a{p.mass, p.damping, p.stiffness};
    Admittance adm(p);
    adm.setState(0.0, 1.0 / p.mass);  // a unit impulse leaves y = 0, dy/dt = 1/m
    double peak = 0.0;
    for (int i = 1; i <= 3000; ++i) peak = std::max(peak, std::fabs(a.impulse(i * 0.002)));
    for (int i = 1; i <= 3000; ++i) {
      adm.step(0.0, 0.002);
      ASSERT_NEAR(adm.output(), a.impulse(i * 0.002), kRelTol * peak) << "m=" << p.mass << " i=" << i;
    }
  }
}

TEST(Admittance, StableAtLargeDt) {
  for (const AdmittanceParams& p : kCases) {
    Admittance adm(p);
    for (int i = 0; i < 5000; ++i) {
      const double y = adm.step(i % 50 < 25 ? 30.0 : -30.0, 0.1);
      ASSERT_TRUE(std::isfinite(y));
      ASSERT_LE(std::fabs(y), 2.0 * 30.0 / p.stiffness + 1e-9);  // bounded by the peak of the step response
    }
    for (int i = 0; i < 1000; ++i) adm.step(0.0, 0.1);
    EXPECT_NEAR(adm.output(), 0.0, 1e-9);
  }
}

TEST(Admittance, BadInputKeepsPreviousOutput) {
  Admittance adm(AdmittanceParams{2.0, 16.0, 32.0});
  adm.step(20.0, 0.02);
  const double y = adm.output();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(adm.step(nan, 0.02), y);
  EXPECT_EQ(adm.step(inf, 0.02), y);
  EXPECT_EQ(adm.step(20.0, nan), y);
  EXPECT_EQ(adm.step(20.0, 0.0), y);
  EXPECT_EQ(adm.step(20.0, -1.0), y);
  EXPECT_EQ(adm.step(20.0, 1.5), y);     // longer than kMaxStep: a data gap
  adm.setState(nan, 0.0);
  EXPECT_EQ(adm.output(), y);
  EXPECT_TRUE(std::isfinite(adm.step(20.0, Admittance::kMaxStep)));
  // absurd but finite forces give a finite (if absurd) output; limiting it is the safety layer's job
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(std::isfinite(adm.step(1e300, 0.1)));
}

TEST(Admittance, RefusesAbsurdParameters) {
  Admittance adm(AdmittanceParams{2.0, 16.0, 32.0});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const AdmittanceParams& bad : {AdmittanceParams{0.0, 1, 1}, AdmittanceParams{-1, 1, 1}, AdmittanceParams{1, 0, 1},
                                      AdmittanceParams{1, 1, 0}, AdmittanceParams{nan, 1, 1}, AdmittanceParams{1, nan, 1},
                                      AdmittanceParams{1, 1, std::numeric_limits<double>::infinity()}}) {
    EXPECT_FALSE(validate(bad).empty());
    EXPECT_FALSE(adm.setParams(bad));
    EXPECT_EQ(adm.params().mass, 2.0);
  }
  EXPECT_TRUE(validate(AdmittanceParams{1, 1, 1}).empty());
  // a constructor given nonsense falls back to the defaults rather than running an unstable law
  Admittance fallback(AdmittanceParams{1, -5, 1});
  EXPECT_TRUE(validate(fallback.params()).empty());
}
