#include "fuzzy_walker/core/body/keypoints.h"

#include <algorithm>
#include <cmath>

namespace fuzzy_walker {
namespace core {

bool Pinhole::valid() const {
  return std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) && std::isfinite(cy) && fx > 0 && fy > 0;
}

Eigen::Vector3d deproject(double x, double y, double z, const Pinhole& c) {
  return Eigen::Vector3d((x - c.cx) * z / c.fx, (y - c.cy) * z / c.fy, z);
}

double robustDepth(const float* depth, int width, int height, std::size_t stride, double u, double v, int half,
                   int min_valid, double max_depth) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(u) || !std::isfinite(v)) return nan;
  const int cu = static_cast<int>(std::lround(u)), cv = static_cast<int>(std::lround(v));
  if (cu < 0 || cv < 0 || cu >= width || cv >= height) return nan;
  float values[121];
  half = std::max(0, std::min(5, half));
  int n = 0;
  for (int y = cv - half; y <= cv + half; ++y)
    for (int x = cu - half; x <= cu + half; ++x) {
      if (x < 0 || y < 0 || x >= width || y >= height) continue;
      const float d = depth[static_cast<std::size_t>(y) * stride + x];
      if (std::isfinite(d) && d > 0.0f && d <= max_depth) values[n++] = d;
    }
  if (n < std::max(1, min_valid)) return nan;
  std::nth_element(values, values + n / 2, values + n);
  double m = values[n / 2];
  if (n % 2 == 0) m = 0.5 * (m + *std::max_element(values, values + n / 2));
  return m;
}

bool PersonSelector::trunk(const Skeleton3& s, Eigen::Vector3d* centre) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (int j : {RIGHT_SHOULDER, LEFT_SHOULDER, RIGHT_HIP, LEFT_HIP, NECK})
    if (s[j].valid && s[j].position.allFinite()) {
      sum += s[j].position;
      ++n;
    }
  if (n == 0) return false;
  *centre = sum / n;
  return true;
}

int PersonSelector::select(const std::vector<Skeleton3>& people, const std::vector<int>& ids) {
  int nearest = -1, tracked = -1;
  double nearest_d = 1e300, tracked_d = 1e300;
  for (std::size_t i = 0; i < people.size(); ++i) {
    Eigen::Vector3d c;
    if (!trunk(people[i], &c)) continue;
    const double d = c.head<2>().norm();  // distance on the floor plane
    if (d < nearest_d) {
      nearest_d = d;
      nearest = static_cast<int>(i);
    }
    if (i < ids.size() && ids[i] == tracked_id_ && tracked_id_ >= 0) {
      tracked = static_cast<int>(i);
      tracked_d = d;
    }
  }
  if (tracked >= 0 && tracked_d <= nearest_d + keep_margin_) return tracked;
  if (nearest >= 0) tracked_id_ = static_cast<std::size_t>(nearest) < ids.size() ? ids[nearest] : -1;
  return nearest;
}

void PlausibilityFilter::setLimits(double max_jump, int reacquire) {
  if (std::isfinite(max_jump) && max_jump > 0) max_jump_ = max_jump;
  if (reacquire >= 1) reacquire_ = reacquire;
}

void PlausibilityFilter::reset() {
  last_ = Skeleton3();
  std::fill(std::begin(rejected_), std::end(rejected_), 0);
}

int PlausibilityFilter::apply(Skeleton3* s) {
  int rejected = 0;
  for (int j = 0; j < BODY18_COUNT; ++j) {
    Keypoint3& k = (*s)[j];
    if (!k.valid || !k.position.allFinite()) {
      k.valid = false;
      continue;
    }
    if (last_[j].valid && (k.position - last_[j].position).norm() > max_jump_ && ++rejected_[j] < reacquire_) {
      k.valid = false;
      ++rejected;
      continue;
    }
    rejected_[j] = 0;
    last_[j] = k;
  }
  return rejected;
}

}  // namespace core
}  // namespace fuzzy_walker
