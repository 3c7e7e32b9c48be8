#include "fuzzy_walker/core/body/abduction.h"

#include <algorithm>
#include <cmath>

namespace fuzzy_walker {
namespace core {

bool parseSide(const std::string& text, Side* side) {
  if (text == "right") { *side = Side::Right; return true; }
  if (text == "left") { *side = Side::Left; return true; }
  return false;
}

const char* sideName(Side side) { return side == Side::Right ? "right" : "left"; }

AbductionResult shoulderAbduction(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow,
                                  const Eigen::Vector3d& hip, double min_segment_m) {
  AbductionResult r;
  if (!shoulder.allFinite() || !elbow.allFinite() || !hip.allFinite() || !std::isfinite(min_segment_m)) return r;
  const double a = (elbow - shoulder).norm();  // upper arm
  const double b = (hip - shoulder).norm();    // trunk side
  const double c = (elbow - hip).norm();       // side opposite the shoulder angle
  if (!(a >= min_segment_m) || !(b >= min_segment_m)) return r;
  // Cosine rule; rounding can push the ratio a hair outside [-1, 1] for nearly collinear points.
  const double cos_angle = std::max(-1.0, std::min(1.0, (a * a + b * b - c * c) / (2.0 * a * b)));
  r.angle_deg = std::acos(cos_angle) * 180.0 / M_PI;
  r.valid = std::isfinite(r.angle_deg);
  if (!r.valid) r.angle_deg = 0.0;
  return r;
}

AbductionResult shoulderAbduction(const Skeleton3& s, Side side, double min_segment_m) {
  const int shoulder = side == Side::Right ? RIGHT_SHOULDER : LEFT_SHOULDER;
  const int elbow = side == Side::Right ? RIGHT_ELBOW : LEFT_ELBOW;
  const int hip = side == Side::Right ? RIGHT_HIP : LEFT_HIP;
  if (!s[shoulder].valid || !s[elbow].valid || !s[hip].valid) return AbductionResult();
  return shoulderAbduction(s[shoulder].position, s[elbow].position, s[hip].position, min_segment_m);
}

}  // namespace core
}  // namespace fuzzy_walker
