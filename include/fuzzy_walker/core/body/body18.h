#pragma once
// ZED BODY_18 (COCO-18 order) keypoint indices and bones. ROS-free.
#include <Eigen/Core>
#include <array>
#include <limits>
#include <utility>

namespace fuzzy_walker {
namespace core {

enum Body18 : int {
  NOSE = 0, NECK = 1,
  RIGHT_SHOULDER = 2, RIGHT_ELBOW = 3, RIGHT_WRIST = 4,
  LEFT_SHOULDER = 5, LEFT_ELBOW = 6, LEFT_WRIST = 7,
  RIGHT_HIP = 8, RIGHT_KNEE = 9, RIGHT_ANKLE = 10,
  LEFT_HIP = 11, LEFT_KNEE = 12, LEFT_ANKLE = 13,
  RIGHT_EYE = 14, LEFT_EYE = 15, RIGHT_EAR = 16, LEFT_EAR = 17,
  BODY18_COUNT = 18
};

/// The 18 bones drawn for BODY_18 (same pairs as Stereolabs' BODY_18_BONES).
constexpr std::array<std::pair<int, int>, 18> kBody18Bones{{
    {0, 1}, {0, 14}, {14, 16}, {0, 15}, {15, 17},  // head
    {1, 2}, {2, 3}, {3, 4},                        // right arm
    {1, 5}, {5, 6}, {6, 7},                        // left arm
    {2, 8}, {8, 9}, {9, 10},                       // right leg
    {5, 11}, {11, 12}, {12, 13},                   // left leg
    {8, 11}}};                                     // pelvis cross-link (2-5 is covered by the neck bones)

/// One 3D keypoint in metres. `valid` is false for hidden joints (ZED sends NaN) or low confidence.
struct Keypoint3 {
  Eigen::Vector3d position{Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())};
  double confidence{0.0};  // [0, 1]
  bool valid{false};
};

using Skeleton3 = std::array<Keypoint3, BODY18_COUNT>;

}  // namespace core
}  // namespace fuzzy_walker
