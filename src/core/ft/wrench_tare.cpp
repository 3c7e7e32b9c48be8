#include "fuzzy_walker/core/ft/wrench_tare.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fuzzy_walker {
namespace core {

std::string validate(const TareLimits& l) {
  for (double v : {l.max_force_sd, l.max_torque_sd, l.max_force, l.max_torque})
    if (!std::isfinite(v) || v < 0.0) return "tare limits must be finite and >= 0 (0: no limit)";
  return std::string();
}

WrenchTare::WrenchTare(std::size_t samples) { setSamples(samples); }

void WrenchTare::setSamples(std::size_t samples) {
  ring_.assign(samples == 0 ? 1 : samples, Wrench6{});
  head_ = count_ = 0;
}

bool WrenchTare::apply(const Wrench6& raw, Wrench6* tared) {
  for (double v : raw)
    if (!std::isfinite(v)) return false;
  ring_[head_] = raw;
  head_ = (head_ + 1) % ring_.size();
  if (count_ < ring_.size()) ++count_;
  for (int i = 0; i < 6; ++i) (*tared)[i] = raw[i] - bias_[i];
  return true;
}

bool WrenchTare::tare(std::string* why, const TareLimits& limits) {
  if (count_ < ring_.size()) {
    if (why) *why = "need " + std::to_string(ring_.size()) + " recent samples, have " + std::to_string(count_);
    return false;
  }
  // the mean and spread over the window, summed once per tare (a tare is rare; the per-sample path stays O(1))
  const double n = static_cast<double>(ring_.size());
  Wrench6 mean{};
  for (const Wrench6& w : ring_)
    for (int i = 0; i < 6; ++i) mean[i] += w[i] / n;
  for (int i = 0; i < 6; ++i) {
    double ss = 0.0;
    for (const Wrench6& w : ring_) ss += (w[i] - mean[i]) * (w[i] - mean[i]);
    spread_[i] = std::sqrt(ss / n);
  }
  const double force = std::sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]);
  const double torque = std::sqrt(mean[3] * mean[3] + mean[4] * mean[4] + mean[5] * mean[5]);
  const double force_sd = std::max({spread_[0], spread_[1], spread_[2]});
  const double torque_sd = std::max({spread_[3], spread_[4], spread_[5]});
  std::ostringstream w;
  w.setf(std::ios::fixed);
  w.precision(2);
  if (limits.max_force_sd > 0 && force_sd > limits.max_force_sd)
    w << "the force spread " << force_sd << " N is above " << limits.max_force_sd << " N: something moves the handle";
  else if (limits.max_torque_sd > 0 && torque_sd > limits.max_torque_sd)
    w << "the torque spread " << torque_sd << " N m is above " << limits.max_torque_sd << " N m: something moves the handle";
  else if (limits.max_force > 0 && force > limits.max_force)
    w << "the bias " << force << " N is above " << limits.max_force << " N: a load on the handle";
  else if (limits.max_torque > 0 && torque > limits.max_torque)
    w << "the bias torque " << torque << " N m is above " << limits.max_torque << " N m: a load on the handle";
  if (!w.str().empty()) {
    if (why) *why = w.str();
    return false;
  }
  bias_ = mean;
  return true;
}

}  // namespace core
}  // namespace fuzzy_walker
