#include "fuzzy_walker/core/ft/wrench_tare.h"

#include <cmath>

namespace fuzzy_walker {
namespace core {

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

bool WrenchTare::tare(std::string* why) {
  if (count_ < ring_.size()) {
    if (why) *why = "need " + std::to_string(ring_.size()) + " recent samples, have " + std::to_string(count_);
    return false;
  }
  // the mean over the window, summed once per tare (a tare is rare; the per-sample path stays O(1))
  Wrench6 sum{};
  for (const Wrench6& w : ring_)
    for (int i = 0; i < 6; ++i) sum[i] += w[i];
  for (int i = 0; i < 6; ++i) bias_[i] = sum[i] / static_cast<double>(ring_.size());
  return true;
}

}  // namespace core
}  // namespace fuzzy_walker
