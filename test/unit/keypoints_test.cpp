#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fuzzy_walker/core/body/keypoints.h"

using namespace fuzzy_walker::core;

TEST(Keypoints, DeprojectionInvertsTheProjection) {
  const Pinhole cam{700.0, 705.0, 640.0, 360.0};
  ASSERT_TRUE(cam.valid());
  const Eigen::Vector3d p(0.31, -0.22, 1.7);
  const double x = cam.fx * p.x() / p.z() + cam.cx, y = cam.fy * p.y() / p.z() + cam.cy;
  EXPECT_LT((deproject(x, y, p.z(), cam) - p).norm(), 1e-12);
  EXPECT_FALSE((Pinhole{0, 700, 640, 360}).valid());
  EXPECT_FALSE((Pinhole{700, 700, std::nan(""), 360}).valid());
}

TEST(Keypoints, RobustDepthSkipsHolesAndOutliers) {
  const int w = 20, h = 10;
  std::vector<float> d(w * h, 2.0f);
  d[5 * w + 5] = 0.0f;                                      // a hole at the keypoint itself
  d[5 * w + 6] = std::numeric_limits<float>::quiet_NaN();  // and beside it
  d[4 * w + 5] = 9.0f;                                      // a flicker
  EXPECT_DOUBLE_EQ(robustDepth(d.data(), w, h, w, 5.2, 4.9, 2, 5, 8.0), 2.0);
  std::vector<float> holes(w * h, 0.0f);
  holes[5 * w + 5] = 1.5f;
  EXPECT_TRUE(std::isnan(robustDepth(holes.data(), w, h, w, 5, 5, 2, 5, 8.0)));  // too few valid pixels
  EXPECT_TRUE(std::isnan(robustDepth(d.data(), w, h, w, -3, 5, 2, 1, 8.0)));    // outside
  EXPECT_TRUE(std::isnan(robustDepth(d.data(), w, h, w, std::nan(""), 5, 2, 1, 8.0)));
  EXPECT_DOUBLE_EQ(robustDepth(d.data(), w, h, w, 0, 0, 1, 1, 8.0), 2.0);  // the border clips the window
}

namespace {
Skeleton3 person(double x, double y) {
  Skeleton3 s;
  for (int j : {NECK, RIGHT_SHOULDER, LEFT_SHOULDER, RIGHT_HIP, LEFT_HIP}) {
    s[j].position = Eigen::Vector3d(x, y, 1.2);
    s[j].valid = true;
  }
  return s;
}
}  // namespace

TEST(Keypoints, NearestPersonWithAStableTrack) {
  PersonSelector sel(0.3);
  std::vector<Skeleton3> people = {person(-2.0, 0.5), person(-0.5, 0.0)};
  EXPECT_EQ(sel.select(people, {7, 9}), 1);
  EXPECT_EQ(sel.trackedId(), 9);
  // someone else comes a little nearer: keep the track
  people = {person(-0.45, 0.1), person(-0.6, 0.0)};
  EXPECT_EQ(sel.select(people, {7, 9}), 1);
  // much nearer: switch
  people = {person(-0.1, 0.0), person(-1.5, 0.0)};
  EXPECT_EQ(sel.select(people, {7, 9}), 0);
  EXPECT_EQ(sel.trackedId(), 7);
  Skeleton3 empty;
  EXPECT_EQ(sel.select({empty}, {3}), -1);
}

TEST(Keypoints, PlausibilityRejectsJumpsThenReacquires) {
  PlausibilityFilter f(0.25, 3);
  Skeleton3 s;
  s[RIGHT_ELBOW].position = Eigen::Vector3d(0, 0, 1);
  s[RIGHT_ELBOW].valid = true;
  EXPECT_EQ(f.apply(&s), 0);
  Skeleton3 jump = s;
  jump[RIGHT_ELBOW].position.z() = 1.5;  // +50 cm depth flicker
  EXPECT_EQ(f.apply(&jump), 1);
  EXPECT_FALSE(jump[RIGHT_ELBOW].valid);
  Skeleton3 back = s;
  back[RIGHT_ELBOW].position.z() = 1.02;
  EXPECT_EQ(f.apply(&back), 0);
  EXPECT_TRUE(back[RIGHT_ELBOW].valid);
  for (int i = 0; i < 2; ++i) {
    Skeleton3 moved = s;
    moved[RIGHT_ELBOW].position.x() = 1.0;
    EXPECT_EQ(f.apply(&moved), 1);
  }
  Skeleton3 moved = s;
  moved[RIGHT_ELBOW].position.x() = 1.0;
  EXPECT_EQ(f.apply(&moved), 0);  // third time in a row: accepted
  EXPECT_TRUE(moved[RIGHT_ELBOW].valid);
  Skeleton3 nan = s;
  nan[RIGHT_ELBOW].position.x() = std::nan("");
  f.apply(&nan);
  EXPECT_FALSE(nan[RIGHT_ELBOW].valid);
}
