#pragma once
// A launch ceiling for live reconfiguration, for any parameter struct: each listed field of `p` may move only in
// its safe direction from the same field of `ceiling` (bounded from above or from below). The safety supervisor's
// limits and the contact test use it (core::checkCeiling overloads). ROS-free.
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <sstream>
#include <string>

namespace fuzzy_walker {
namespace core {

template <class Params>
struct CeilingBound {
  const char* name;   // the cfg key, for the message
  const char* unit;   // "" for none
  double Params::*field;
  bool upper;         // true: may not go above the ceiling; false: may not go below it
};

/// Empty when every bound holds, else the first field past its ceiling, with both values. A value equal to its
/// ceiling after a unit round trip (deg/s <-> rad/s) is within it; a value that is not finite never is.
template <class Params>
std::string checkCeilingBounds(const Params& p, const Params& ceiling, std::initializer_list<CeilingBound<Params>> bounds) {
  constexpr double kSlack = 1e-9;
  for (const CeilingBound<Params>& b : bounds) {
    const double v = p.*b.field, lim = ceiling.*b.field;
    const double slack = kSlack * std::max(1.0, std::fabs(lim));
    if (std::isfinite(v) && (b.upper ? v <= lim + slack : v >= lim - slack)) continue;
    std::ostringstream w;
    const std::string unit = *b.unit ? std::string(" ") + b.unit : std::string();
    w << b.name << " = " << v << unit << " is " << (b.upper ? "above" : "below") << " its launch ceiling " << lim << unit;
    return w.str();
  }
  return std::string();
}

}  // namespace core
}  // namespace fuzzy_walker
