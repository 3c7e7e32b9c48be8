#pragma once
// Shoulder abduction angle from 3D keypoints (paper, "Vision-Based Rotation Intention Detection").
#include <Eigen/Core>
#include <string>

#include "fuzzy_walker/core/body/body18.h"

namespace fuzzy_walker {
namespace core {

/// The working (non-paretic) side whose shoulder is tracked.
enum class Side { Right, Left };

bool parseSide(const std::string& text, Side* side);  // "right" | "left"
const char* sideName(Side side);

struct AbductionResult {
  bool valid{false};
  double angle_deg{0.0};  // meaningful only when valid; never NaN
};

/// Angle at the shoulder between shoulder->elbow and shoulder->hip, by the cosine rule, in degrees [0, 180].
/// Invalid (never NaN) when any point is non-finite or a side of the triangle is shorter than
/// `min_segment_m` [m] (the two vectors are then too short to define a direction).
AbductionResult shoulderAbduction(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow,
                                  const Eigen::Vector3d& hip, double min_segment_m = 0.02);

/// Same, taking the shoulder/elbow/hip of `side` from a BODY_18 skeleton. Invalid if any of the three
/// keypoints is flagged invalid.
AbductionResult shoulderAbduction(const Skeleton3& skeleton, Side side, double min_segment_m = 0.02);

}  // namespace core
}  // namespace fuzzy_walker
