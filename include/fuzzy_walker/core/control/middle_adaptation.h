#pragma once
// Online adaptation of the Middle abduction term (the paper's future work). A user's straight-walking posture
// drifts within a session (fatigue, a changed grip), and a Middle centre calibrated in Experiment 1 then sits
// off the posture, so straight walking reaches into Low or High. During confident straight walking only, the
// Middle centre moves slowly towards the abduction the user holds, never further than a bound from the
// calibrated centre. Low and High move with it and keep their calibrated distance: a drift of the posture moves
// the turning postures too, and a High left where it was would fire more and more as the posture comes towards
// it (tried here on paper user 5: with Middle alone tracking a 4 deg drift, the law still turned at 11 deg/s,
// against 18 deg/s uncorrected). The law then reads the abduction less the offset. ROS-free, explicit dt.
#include <array>
#include <string>

#include "fuzzy_walker/core/control/fuzzy_engine.h"

namespace fuzzy_walker {
namespace core {

struct MiddleAdaptationParams {
  bool enabled{false};         // off: the calibrated centre, exactly
  double time_constant{30.0};  // [s] of confident straight walking to move 63 % of the way to the posture
  double max_offset{5.0};      // [deg] from the calibrated Middle centre
  double max_turn_rate{5.0};   // [deg/s] |commanded turn rate|, averaged over hold_time, that counts as straight
  double min_push{5.0};        // [N] push that counts as walking
  /// [s] walking straight this long before it learns (not a passing moment); also the averaging time of the
  /// turn rate, since the fuzzy output flickers with every skeleton and an instant's rate says little.
  double hold_time{1.0};
};
/// Empty when usable, else why not.
std::string validate(const MiddleAdaptationParams& p);

class MiddleAdaptation {
 public:
  /// `calibrated`: the Middle centre of the loaded system [deg]. A different calibrated centre, or switching
  /// the adaptation off, starts it over from the calibrated centre; other changes keep what it learnt.
  void configure(const MiddleAdaptationParams& p, double calibrated);
  const MiddleAdaptationParams& params() const { return p_; }
  /// One period of dt [s] after the fuzzy law ran: `calibrated_terms` the angle terms as calibrated (Low,
  /// Middle, High), `angle_deg` the measured abduction, `push` [N], `turn_rate_dps` the law's command. Returns
  /// the offset for the next period [deg] (0 while disabled). Non-finite inputs learn nothing.
  double step(const std::array<GaussianTerm, 3>& calibrated_terms, double angle_deg, double push,
              double turn_rate_dps, double dt);
  /// Back to the calibrated centre, explicitly (a new participant, a new session).
  void reset();
  double calibrated() const { return calibrated_; }
  double centre() const { return calibrated_ + offset_; }
  double offset() const { return offset_; }  // [deg] centre - calibrated
  /// Whether the last step counted as confident straight walking (walking straight for hold_time, the turn rate
  /// small on average, Middle the strongest abduction term at this instant) and learnt.
  bool learning() const { return learning_; }

 private:
  MiddleAdaptationParams p_;
  double calibrated_{0.0}, offset_{0.0}, straight_for_{0.0}, turn_average_{0.0};
  bool have_{false}, learning_{false};
};

}  // namespace core
}  // namespace fuzzy_walker
