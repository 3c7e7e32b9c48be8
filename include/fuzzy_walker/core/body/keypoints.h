#pragma once
// From detector output to a plausible 3D skeleton: pinhole deprojection, robust depth, choosing one person,
// and a frame-to-frame plausibility check. ROS-free.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "fuzzy_walker/core/body/body18.h"

namespace fuzzy_walker {
namespace core {

struct Pinhole {
  double fx{0}, fy{0}, cx{0}, cy{0};  // [px]
  bool valid() const;                 // finite, fx and fy > 0
};

/// The paper's deprojection: X = (x - cx) Z / fx, Y = (y - cy) Z / fy, Z = depth [m] (camera optical frame:
/// x right, y down, z forward). (x, y) must already be undistorted pixel coordinates.
Eigen::Vector3d deproject(double x, double y, double z, const Pinhole& cam);

/// Median of the valid depths [m] in a (2 half + 1)^2 window around pixel (u, v) of a row-major float image
/// (stride in floats). Holes (NaN, Inf, <= 0, > max_depth) are skipped. Returns NaN when fewer than
/// `min_valid` pixels are valid or (u, v) is outside the image.
double robustDepth(const float* depth, int width, int height, std::size_t stride, double u, double v, int half,
                   int min_valid, double max_depth);

/// Picks the person to track among several skeletons in the walker frame: the one whose trunk (mean of the valid
/// shoulders and hips) is nearest the walker's origin; the current track is kept while it stays within
/// `keep_margin` [m] of the nearest, so two people at a similar distance do not make it flicker.
class PersonSelector {
 public:
  explicit PersonSelector(double keep_margin = 0.3) : keep_margin_(keep_margin) {}
  /// Index into `people`, or -1 if none has a trunk. `ids` are the detector's track ids (same order).
  int select(const std::vector<Skeleton3>& people, const std::vector<int>& ids);
  int trackedId() const { return tracked_id_; }
  static bool trunk(const Skeleton3& s, Eigen::Vector3d* centre);

 private:
  double keep_margin_;
  int tracked_id_{-1};
};

/// Marks a joint invalid for a frame when it moved more than `max_jump` [m] since its last accepted position
/// (the +-50 cm depth flicker users report). After `reacquire` consecutive rejections the new position is
/// accepted, because a person who really moved must not be rejected forever.
class PlausibilityFilter {
 public:
  PlausibilityFilter(double max_jump = 0.25, int reacquire = 5) : max_jump_(max_jump), reacquire_(reacquire) {}
  void setLimits(double max_jump, int reacquire);
  /// Filters in place; returns how many joints were rejected in this frame.
  int apply(Skeleton3* s);
  void reset();

 private:
  double max_jump_;
  int reacquire_;
  Skeleton3 last_;
  int rejected_[BODY18_COUNT]{};
};

}  // namespace core
}  // namespace fuzzy_walker
