#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <random>

#include "fuzzy_walker/core/control/fuzzy_engine.h"
#include "fuzzy_walker/core/control/user_profile.h"

using namespace fuzzy_walker::core;

namespace {
constexpr double kCentroidTol = 0.02;  // deg/s, against a 200k-sample double-precision reference

FuzzySystem paperSystem(int user) {
  UserProfile p;
  paperProfile(user, &p);
  return makeSystem(p);
}

// Straightforward Mamdani evaluation written independently of the engine (double precision, fine grid).
double referenceCentroid(const FuzzySystem& f, double torque, double angle) {
  auto g = [](double x, const GaussianTerm& t) { return std::exp(-0.5 * std::pow((x - t.center) / t.width, 2)); };
  torque = std::min(std::max(torque, f.torque[0].center), f.torque[2].center);
  angle = std::min(std::max(angle, f.angle[0].center), f.angle[2].center);
  double s[5] = {0, 0, 0, 0, 0};
  for (int a = 0; a < 3; ++a)
    for (int t = 0; t < 3; ++t)
      s[f.rules[a][t]] = std::max(s[f.rules[a][t]], std::min(g(angle, f.angle[a]), g(torque, f.torque[t])));
  const int n = 200000;
  const double h = (f.steer_max - f.steer_min) / n;
  double num = 0, den = 0;
  for (int i = 0; i < n; ++i) {
    const double y = f.steer_min + (i + 0.5) * h;
    double e = 0;
    for (int k = 0; k < 5; ++k) e = std::max(e, std::min(s[k], g(y, f.steer[k])));
    num += e * y;
    den += e;
  }
  return num / den;
}
}  // namespace

TEST(FuzzyEngine, PaperRuleTable) {
  const auto r = paperRules();
  EXPECT_EQ(r[LOW][NEGATIVE], SHARP_RIGHT);
  EXPECT_EQ(r[LOW][NEUTRAL], STRAIGHT);
  EXPECT_EQ(r[LOW][POSITIVE], STRAIGHT);
  EXPECT_EQ(r[MIDDLE][NEGATIVE], GENTLE_RIGHT);
  EXPECT_EQ(r[MIDDLE][NEUTRAL], STRAIGHT);
  EXPECT_EQ(r[MIDDLE][POSITIVE], STRAIGHT);
  EXPECT_EQ(r[HIGH][NEGATIVE], GENTLE_RIGHT);
  EXPECT_EQ(r[HIGH][NEUTRAL], GENTLE_LEFT);
  EXPECT_EQ(r[HIGH][POSITIVE], SHARP_LEFT);
  const auto m = mirrorRules(r);
  EXPECT_EQ(m[HIGH][NEGATIVE], SHARP_RIGHT);  // left arm: high abduction plus clockwise torque
  EXPECT_EQ(m[LOW][POSITIVE], SHARP_LEFT);
  EXPECT_EQ(mirrorRules(m), r);
}

TEST(FuzzyEngine, MatchesReferenceForEveryUser) {
  std::mt19937 rng(3);
  for (int user = 1; user <= 5; ++user) {
    const FuzzySystem f = paperSystem(user);
    FuzzyEngine engine;
    ASSERT_TRUE(engine.configure(f));
    EXPECT_TRUE(engine.centreOrdered());  // equal steering widths: the direct path is the one tested here
    std::uniform_real_distribution<double> torque(-8.0, 10.0), angle(f.angle[0].center - 3, f.angle[2].center + 3);
    for (int i = 0; i < 60; ++i) {
      const double t = torque(rng), a = angle(rng);
      ASSERT_NEAR(engine.centroid(t, a), referenceCentroid(f, t, a), kCentroidTol) << "user " << user << " t=" << t
                                                                                   << " a=" << a;
    }
    EXPECT_EQ(engine.fallbackCount(), 0u);
  }
}

TEST(FuzzyEngine, UnequalWidthsAndOddShapes) {
  // Wide and narrow steering terms make non-neighbouring terms cross; the exact sweep must still follow the max.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> width(3.0, 40.0), torque(-6, 8), angle(18, 42);
  for (int trial = 0; trial < 40; ++trial) {
    FuzzySystem f = paperSystem(5);
    for (GaussianTerm& t : f.steer) t.width = width(rng);
    FuzzyEngine engine;
    ASSERT_TRUE(engine.configure(f));
    for (int i = 0; i < 10; ++i) {
      const double t = torque(rng), a = angle(rng);
      ASSERT_NEAR(engine.centroid(t, a), referenceCentroid(f, t, a), kCentroidTol) << "trial " << trial;
    }
    EXPECT_EQ(engine.fallbackCount(), 0u);
  }
}

TEST(FuzzyEngine, CentreOrderDecidedPerPairOverTheUniverse) {
  // Slightly unequal widths keep the order on +-126 deg/s (direct path, its general crossing formula); a wide
  // Straight term overtakes its neighbours inside the universe (general sweep). Both against the reference.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> torque(-6, 8), angle(18, 42);
  const double widths[2][5] = {{11.5, 12.5, 12.0, 12.8, 11.8}, {12.0, 12.0, 40.0, 12.0, 12.0}};
  for (int c = 0; c < 2; ++c) {
    FuzzySystem f = paperSystem(5);
    for (int k = 0; k < 5; ++k) f.steer[k].width = widths[c][k];
    FuzzyEngine engine;
    ASSERT_TRUE(engine.configure(f));
    EXPECT_EQ(engine.centreOrdered(), c == 0);
    for (int i = 0; i < 80; ++i) {
      const double t = torque(rng), a = angle(rng);
      ASSERT_NEAR(engine.centroid(t, a), referenceCentroid(f, t, a), kCentroidTol) << "widths " << c << " t=" << t
                                                                                   << " a=" << a;
    }
    EXPECT_EQ(engine.fallbackCount(), 0u);
  }
  // A narrower universe can restore the order a wide term breaks farther out.
  FuzzySystem f = paperSystem(5);
  f.steer[2].width = 16.0;  // overtakes Gentle Right at -103 deg/s (and Gentle Left at +103)
  FuzzyEngine engine;
  ASSERT_TRUE(engine.configure(f));
  const bool wide = engine.centreOrdered();
  f.steer_min = -95.0;
  f.steer_max = 95.0;
  f.steer_limit = 90.0;
  ASSERT_TRUE(engine.configure(f));
  EXPECT_FALSE(wide);
  EXPECT_TRUE(engine.centreOrdered());
}

TEST(FuzzyEngine, EqualStrengthsAndOverlappingPlateaus) {
  // Two rules firing at the same level give touching or overlapping plateaus; a switch anywhere in the overlap
  // integrates the same, so the direct path must agree with the reference there too.
  for (int user = 1; user <= 5; ++user) {
    const FuzzySystem f = paperSystem(user);
    FuzzyEngine engine;
    ASSERT_TRUE(engine.configure(f));
    // where Low and Middle (and Middle and High) are equally true, and where Negative and Neutral are
    for (int ai = 0; ai < 2; ++ai)
      for (int ti = 0; ti < 2; ++ti) {
        const GaussianTerm &a0 = f.angle[ai], &a1 = f.angle[ai + 1], &t0 = f.torque[ti], &t1 = f.torque[ti + 1];
        const double a = (a0.center / a0.width + a1.center / a1.width) / (1 / a0.width + 1 / a1.width);
        const double t = (t0.center / t0.width + t1.center / t1.width) / (1 / t0.width + 1 / t1.width);
        for (double da : {0.0, 0.3, -0.3})
          for (double dt : {0.0, 0.2, -0.2})
            ASSERT_NEAR(engine.centroid(t + dt, a + da), referenceCentroid(f, t + dt, a + da), kCentroidTol)
                << "user " << user << " t=" << t + dt << " a=" << a + da;
      }
  }
}

TEST(FuzzyEngine, InputsAtAndNearTermCentres) {
  // A strength a hair below 1 gives a plateau far narrower than the sweep's tolerance (seen as 99 deg/s at
  // angle 39.059999999999995, one ulp under user 5's High centre).
  for (int user = 1; user <= 5; ++user) {
    const FuzzySystem f = paperSystem(user);
    FuzzyEngine engine;
    ASSERT_TRUE(engine.configure(f));
    for (const GaussianTerm& ta : f.angle)
      for (const GaussianTerm& tt : f.torque)
        for (double d : {0.0, 1e-15, -1e-15, 1e-12, -1e-12, 1e-9, -1e-9, 1e-6, -1e-6}) {
          const double a = ta.center + d * ta.center, t = tt.center + d;
          ASSERT_NEAR(engine.centroid(t, a), referenceCentroid(f, t, a), kCentroidTol)
              << "user " << user << " t=" << t << " a=" << std::setprecision(17) << a;
        }
  }
  FuzzyEngine engine;
  ASSERT_TRUE(engine.configure(paperSystem(5)));
  EXPECT_LT(engine.infer(6.0, 39.059999999999995).turn_rate_dps, 89.5);
}

TEST(FuzzyEngine, DecisionsHaveTheRightSign) {
  for (int user = 1; user <= 5; ++user) {
    const FuzzySystem f = paperSystem(user);
    FuzzyEngine engine;
    ASSERT_TRUE(engine.configure(f));
    const double left = engine.infer(f.torque[POSITIVE].center, f.angle[HIGH].center).turn_rate_dps;
    const double straight = engine.infer(f.torque[NEUTRAL].center, f.angle[MIDDLE].center).turn_rate_dps;
    const double push = engine.infer(f.torque[POSITIVE].center, f.angle[MIDDLE].center).turn_rate_dps;
    const double right = engine.infer(f.torque[NEGATIVE].center, f.angle[LOW].center).turn_rate_dps;
    EXPECT_GE(left, 85.0) << "user " << user;   // a saturated Sharp Left reaches the steering range
    EXPECT_LE(right, -85.0) << "user " << user;
    EXPECT_NEAR(straight, 0.0, 1.0) << "user " << user;
    EXPECT_NEAR(push, 0.0, 5.0) << "user " << user;  // push-induced torque alone does not turn the walker
    // beyond the outermost centres the inputs saturate
    EXPECT_NEAR(engine.infer(50.0, 170.0).turn_rate_dps, left, 1e-9);
    EXPECT_NEAR(engine.infer(-50.0, -10.0).turn_rate_dps, right, 1e-9);
  }
}

TEST(FuzzyEngine, ActivationsAndStrengthsReported) {
  FuzzyEngine engine;
  const FuzzySystem f = paperSystem(5);
  ASSERT_TRUE(engine.configure(f));
  const FuzzyEngine::Result r = engine.infer(f.torque[POSITIVE].center, f.angle[HIGH].center);
  EXPECT_DOUBLE_EQ(r.activation[HIGH][POSITIVE], 1.0);
  EXPECT_DOUBLE_EQ(r.steer_strength[SHARP_LEFT], 1.0);
  EXPECT_LT(r.steer_strength[SHARP_RIGHT], 1e-6);
}

TEST(FuzzyEngine, OutputClampedToSteerLimit) {
  FuzzySystem f = paperSystem(5);
  f.steer_limit = 40.0;
  FuzzyEngine engine;
  ASSERT_TRUE(engine.configure(f));
  EXPECT_DOUBLE_EQ(engine.infer(6.0, 39.06).turn_rate_dps, 40.0);
  EXPECT_GT(engine.centroid(6.0, 39.06), 80.0);
}

TEST(FuzzyEngine, NonFiniteInputIsInvalidAndZero) {
  FuzzyEngine engine;
  EXPECT_FALSE(engine.infer(1.0, 20.0).valid);  // not configured
  ASSERT_TRUE(engine.configure(paperSystem(5)));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (auto in : {std::make_pair(nan, 20.0), std::make_pair(1.0, nan), std::make_pair(inf, 20.0),
                  std::make_pair(1.0, -inf)}) {
    const FuzzyEngine::Result r = engine.infer(in.first, in.second);
    EXPECT_FALSE(r.valid);
    EXPECT_EQ(r.turn_rate_dps, 0.0);
  }
}

TEST(FuzzyEngine, RefusesInconsistentSystems) {
  FuzzyEngine engine;
  const FuzzySystem good = paperSystem(5);
  ASSERT_TRUE(engine.configure(good));
  std::vector<FuzzySystem> bad(8, good);
  bad[0].angle[LOW].center = 30.0;  // Low above Middle
  bad[1].torque[NEUTRAL].width = 0.0;
  bad[2].steer[STRAIGHT].width = -1.0;
  bad[3].angle[HIGH].center = std::numeric_limits<double>::quiet_NaN();
  bad[4].rules[LOW][NEUTRAL] = 5;
  bad[5].steer_min = 200.0;
  bad[6].steer_limit = 0.0;
  bad[7].steer[SHARP_LEFT].center = 130.0;  // outside the universe
  for (const FuzzySystem& f : bad) {
    std::string why;
    EXPECT_FALSE(engine.configure(f, &why));
    EXPECT_FALSE(why.empty());
  }
  std::string why;
  bad[0].angle[LOW].name = "Low";
  engine.configure(bad[0], &why);
  EXPECT_NE(why.find("Low"), std::string::npos) << why;
  // the previous system is still in force
  EXPECT_DOUBLE_EQ(engine.system().angle[LOW].center, good.angle[LOW].center);
  EXPECT_TRUE(engine.infer(1.0, 27.0).valid);
}

TEST(FuzzyEngine, FllExport) {
  FuzzyEngine engine;
  ASSERT_TRUE(engine.configure(paperSystem(5)));
  const std::string fll = engine.toFll(10000);
  EXPECT_NE(fll.find("InputVariable: torque"), std::string::npos);
  EXPECT_NE(fll.find("term: High Gaussian 39.06"), std::string::npos);
  EXPECT_NE(fll.find("defuzzifier: Centroid 10000"), std::string::npos);
  EXPECT_NE(fll.find("rule: if angle is High and torque is Positive then steering is SharpLeft"), std::string::npos);
  EXPECT_NE(fll.find("lock-range: true"), std::string::npos);
  EXPECT_EQ(std::count(fll.begin(), fll.end(), '\n') > 30, true);
}
