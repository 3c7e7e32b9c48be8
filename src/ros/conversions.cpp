#include "fuzzy_walker/ros/conversions.h"

#include <cmath>

namespace fuzzy_walker {

core::Skeleton3 toCore(const Skeleton& msg) {
  core::Skeleton3 s;
  for (int j = 0; j < core::BODY18_COUNT; ++j) {
    const Keypoint3D& k = msg.keypoints[j];
    s[j].position = Eigen::Vector3d(k.position.x, k.position.y, k.position.z);
    s[j].confidence = k.confidence;
    s[j].valid = k.valid && s[j].position.allFinite();
  }
  return s;
}

}  // namespace fuzzy_walker
