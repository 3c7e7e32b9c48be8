#include "fuzzy_walker/core/base/send_phase.h"

#include <algorithm>
#include <cmath>

namespace fuzzy_walker {
namespace core {

SendPhase::SendPhase(double period, double delay, double max_slew, double relock_after, double max_delay, int window)
    : period_(period > 0 ? period : 0.02), min_delay_(delay), max_delay_(std::max(delay, max_delay)),
      max_slew_(max_slew), relock_after_(relock_after),
      enabled_(period > 0 && delay >= 0 && delay < 0.5 * period && max_slew > 0 && max_slew <= 0.5 &&
               relock_after > period && !std::isnan(max_delay) && max_delay < 0.5 * period && window >= 1),
      delay_(delay) {
  if (enabled_ && max_delay_ > min_delay_) lateness_.assign(static_cast<std::size_t>(window), 0.0);
}

void SendPhase::onCommand(double now) {
  if (!enabled_ || !std::isfinite(now)) return;
  if (!locked_ || now - last_command_ > relock_after_ || now < last_command_) {
    locked_ = true;  // the first command, or the first after a gap or a clock step: it defines the grid
    arrival_ = now;
  } else {
    // the grid instant nearest this arrival, then a fifth of the way toward it: one late command (a stall)
    // moves the phase little, a real change of the commands' phase is followed within a few periods
    const double k = std::round((now - arrival_) / period_);
    const double expected = arrival_ + k * period_;
    arrival_ = expected + 0.2 * (now - expected);
    if (!lateness_.empty()) {
      // kept across a relock: the jitter is the computer's, not the grid's
      lateness_[next_slot_] = std::max(0.0, now - expected);
      next_slot_ = (next_slot_ + 1) % lateness_.size();
      const double latest = *std::max_element(lateness_.begin(), lateness_.end());
      delay_ = std::min(max_delay_, min_delay_ + latest);
    }
  }
  last_command_ = now;
}

double SendPhase::next(double now) const {
  const double free_running = now + period_;
  if (!locked_) return free_running;
  // the due instant on the grid nearest one period from now, then at most max_slew of a period toward it
  const double grid = arrival_ + delay_;
  const double due = grid + std::round((free_running - grid) / period_) * period_;
  const double slew = max_slew_ * period_;
  return free_running + std::max(-slew, std::min(slew, due - free_running));
}

}  // namespace core
}  // namespace fuzzy_walker
