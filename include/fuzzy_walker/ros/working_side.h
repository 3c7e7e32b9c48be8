#pragma once
// The working (non-paretic) arm. The participant's profile is its only source: walker.launch loads the profile
// into profile/ and every nodelet that needs the side reads profile/side from there (the launch argument side:=
// overrides it explicitly), so the rule mirroring and the tracked shoulder can never disagree.
#include <ros/ros.h>

#include <string>

#include "fuzzy_walker/core/body/abduction.h"

namespace fuzzy_walker {

constexpr const char* kWorkingSideParam = "profile/side";

/// False, with the reason, when profile/side is missing or neither "right" nor "left".
inline bool readWorkingSide(const ros::NodeHandle& nh, core::Side* side, std::string* why) {
  std::string text;
  if (!nh.getParam(kWorkingSideParam, text)) {
    *why = std::string(kWorkingSideParam) + " is not set (load the participant's profile there, as walker.launch does)";
    return false;
  }
  if (!core::parseSide(text, side)) {
    *why = std::string(kWorkingSideParam) + " must be right or left (got '" + text + "')";
    return false;
  }
  return true;
}

}  // namespace fuzzy_walker
