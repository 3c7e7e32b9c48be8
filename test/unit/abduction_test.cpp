#include <gtest/gtest.h>

#include <cmath>

#include "fuzzy_walker/core/body/abduction.h"

using namespace fuzzy_walker::core;
using Eigen::Vector3d;

namespace {
constexpr double kAngleTol = 1e-9;  // deg
const Vector3d kShoulder(0.0, -0.2, 1.4);
const Vector3d kHip(0.0, -0.15, 0.9);

// Elbow 0.3 m from the shoulder, rotated away from the trunk line by `deg` in the frontal (y-z) plane.
Vector3d elbowAt(double deg) {
  const Vector3d down = (kHip - kShoulder).normalized();
  const Vector3d lateral = Vector3d(0, -1, 0) - Vector3d(0, -1, 0).dot(down) * down;
  const double r = deg * M_PI / 180.0;
  return kShoulder + 0.3 * (std::cos(r) * down + std::sin(r) * lateral.normalized());
}
}  // namespace

TEST(Abduction, KnownAngles) {
  for (double deg : {0.0, 15.04, 27.17, 39.06, 90.0, 135.0, 180.0}) {
    const AbductionResult r = shoulderAbduction(kShoulder, elbowAt(deg), kHip);
    ASSERT_TRUE(r.valid) << deg;
    EXPECT_NEAR(r.angle_deg, deg, deg == 0.0 || deg == 180.0 ? 1e-5 : kAngleTol) << deg;
  }
}

TEST(Abduction, InvalidNeverNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Vector3d bad[] = {Vector3d(nan, 0, 0), Vector3d(0, inf, 0)};
  for (const Vector3d& b : bad) {
    for (int slot = 0; slot < 3; ++slot) {
      const AbductionResult r = shoulderAbduction(slot == 0 ? b : kShoulder, slot == 1 ? b : elbowAt(30),
                                                  slot == 2 ? b : kHip);
      EXPECT_FALSE(r.valid);
      EXPECT_FALSE(std::isnan(r.angle_deg));
    }
  }
  // degenerate: elbow on the shoulder, or hip on the shoulder
  EXPECT_FALSE(shoulderAbduction(kShoulder, kShoulder + Vector3d(0.001, 0, 0), kHip).valid);
  EXPECT_FALSE(shoulderAbduction(kShoulder, elbowAt(30), kShoulder).valid);
  EXPECT_FALSE(shoulderAbduction(kShoulder, elbowAt(30), kHip, nan).valid);
}

TEST(Abduction, SkeletonSides) {
  Skeleton3 s;
  auto set = [&s](int j, const Vector3d& p) {
    s[j].position = p;
    s[j].valid = true;
    s[j].confidence = 1.0;
  };
  set(RIGHT_SHOULDER, kShoulder);
  set(RIGHT_ELBOW, elbowAt(25.0));
  set(RIGHT_HIP, kHip);
  const Vector3d mirror(1, -1, 1);
  set(LEFT_SHOULDER, kShoulder.cwiseProduct(mirror));
  set(LEFT_ELBOW, elbowAt(40.0).cwiseProduct(mirror));
  set(LEFT_HIP, kHip.cwiseProduct(mirror));
  EXPECT_NEAR(shoulderAbduction(s, Side::Right).angle_deg, 25.0, kAngleTol);
  EXPECT_NEAR(shoulderAbduction(s, Side::Left).angle_deg, 40.0, kAngleTol);
  s[RIGHT_ELBOW].valid = false;  // e.g. low confidence: the position alone must not be trusted
  EXPECT_FALSE(shoulderAbduction(s, Side::Right).valid);
  EXPECT_TRUE(shoulderAbduction(s, Side::Left).valid);
}

TEST(Abduction, ParseSide) {
  Side side = Side::Left;
  EXPECT_TRUE(parseSide("right", &side));
  EXPECT_EQ(side, Side::Right);
  EXPECT_TRUE(parseSide("left", &side));
  EXPECT_EQ(side, Side::Left);
  EXPECT_FALSE(parseSide("Right ", &side));
  EXPECT_STREQ(sideName(Side::Right), "right");
}
