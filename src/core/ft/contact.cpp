#include "fuzzy_walker/core/ft/contact.h"

#include "fuzzy_walker/core/ceiling.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fuzzy_walker {
namespace core {

const char* contactName(Contact c) {
  switch (c) {
    case Contact::Held: return "held";
    case Contact::Doubtful: return "doubtful";
    case Contact::Released: return "released";
  }
  return "?";
}

std::string validate(const ContactParams& p) {
  std::ostringstream w;
  auto finite = [](double x) { return std::isfinite(x); };
  if (!finite(p.load_weight) || p.load_weight < 0.0 || p.load_weight > 1.0) w << "load_weight must be in [0, 1]";
  else if (!finite(p.max_lean) || !(p.max_lean > 0.0) || p.max_lean > 500.0) w << "max_lean must be in (0, 500] N";
  else if (!finite(p.hold_effort) || !finite(p.doubt_effort) || !(p.doubt_effort > 0.0) || !(p.doubt_effort < p.hold_effort))
    w << "need 0 < doubt_effort < hold_effort (got " << p.doubt_effort << ", " << p.hold_effort << " N)";
  else if (!finite(p.drop_rate) || !(p.drop_rate > 0.0)) w << "drop_rate must be > 0 N/s";
  else if (!finite(p.rate_window) || !(p.rate_window > 0.0) || p.rate_window > 0.5) w << "rate_window must be in (0, 0.5] s";
  else if (!finite(p.release_time) || p.release_time < 0.0 || p.release_time > 2.0) w << "release_time must be in [0, 2] s";
  else if (!finite(p.hold_time) || p.hold_time < 0.0 || p.hold_time > 2.0) w << "hold_time must be in [0, 2] s";
  return w.str();
}

std::string checkCeiling(const ContactParams& p, const ContactParams& c) {
  using B = CeilingBound<ContactParams>;
  return checkCeilingBounds<ContactParams>(p, c, {
      B{"contact_load_weight", "", &ContactParams::load_weight, true},
      B{"contact_max_lean", "N", &ContactParams::max_lean, true},
      B{"contact_drop_rate", "N/s", &ContactParams::drop_rate, true},
      B{"contact_rate_window", "s", &ContactParams::rate_window, true},
      B{"contact_release_time", "s", &ContactParams::release_time, true},
      B{"contact_hold_effort", "N", &ContactParams::hold_effort, false},
      B{"contact_doubt_effort", "N", &ContactParams::doubt_effort, false},
      B{"contact_hold_time", "s", &ContactParams::hold_time, false},
  });
}

ContactDetector::ContactDetector() { reset(); }

bool ContactDetector::configure(const ContactParams& p, std::string* why) {
  const std::string bad = validate(p);
  if (!bad.empty()) {
    if (why) *why = bad;
    return false;
  }
  p_ = p;
  return true;
}

void ContactDetector::reset() {
  state_ = Contact::Released;
  effort_ = 0.0;
  holding_ = false;
  window_.clear();
  have_t_ = false;
}

Contact ContactDetector::update(double push, double load, double t) {
  const bool finite = std::isfinite(push) && std::isfinite(load) && std::isfinite(t);
  if (!finite) {
    // no trustworthy reading: at most doubt, and start the fall estimate over
    window_.clear();
    holding_ = false;
    if (state_ == Contact::Held) {
      state_ = Contact::Doubtful;
      doubt_since_ = have_t_ ? last_t_ : 0.0;
    }
    return state_;
  }
  if (have_t_ && t < last_t_) {
    // the samples' clock was set back: no fall can be measured across the step, so the estimate starts over
    // and the running hold or doubt is timed from here; the level of this sample is still judged
    window_.clear();
    doubt_since_ = hold_since_ = t;
  }
  last_t_ = t;
  have_t_ = true;
  effort_ = push + p_.load_weight * std::min(std::max(0.0, load), p_.max_lean);
  // how fast the effort falls: by how much it fell from its highest within the last rate_window. A fall of more
  // than drop_rate * rate_window within that window is falling faster than drop_rate. Measured as a fall, not
  // as a slope between two samples, so records whose stamps lie close together (a burst after a stall) cannot
  // turn a small step into a steep slope.
  window_.erase(std::remove_if(window_.begin(), window_.end(), [&](const Sample& s) { return t - s.t > p_.rate_window; }),
                window_.end());
  window_.push_back({t, effort_});
  double highest = effort_;
  for (const Sample& s : window_) highest = std::max(highest, s.e);
  const bool falling = highest - effort_ > p_.drop_rate * p_.rate_window;
  const bool low = effort_ < p_.doubt_effort;
  if (effort_ >= p_.hold_effort && !falling) {
    if (!holding_) {
      holding_ = true;
      hold_since_ = t;
    }
  } else {
    holding_ = false;
  }
  switch (state_) {
    case Contact::Held:
      if (falling || low) {
        state_ = Contact::Doubtful;
        doubt_since_ = t;
      }
      break;
    case Contact::Doubtful:
      if (holding_ && t - hold_since_ >= p_.hold_time) state_ = Contact::Held;
      else if (t - doubt_since_ >= p_.release_time) state_ = Contact::Released;
      break;
    case Contact::Released:
      if (holding_ && t - hold_since_ >= p_.hold_time) state_ = Contact::Held;
      break;
  }
  return state_;
}

}  // namespace core
}  // namespace fuzzy_walker
