#include "fuzzy_walker/core/control/fuzzy_law.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fuzzy_walker/core/control/user_profile.h"

namespace fuzzy_walker {
namespace core {

std::string validate(const FuzzyLawParams& p) {
  std::string why = validate(p.fis);
  if (!why.empty()) return why;
  if (!std::isfinite(p.turn_time_constant) || p.turn_time_constant < 0.0 || p.turn_time_constant > 10.0)
    return "turn_time_constant must be in [0, 10] s";
  return validate(p.adaptation);
}

FuzzyLaw::FuzzyLaw(const SteeringContext& context) : context_(context) {}

bool FuzzyLaw::configure(const ParamSource& params, std::string* why) {
  UserProfile prof;
  prof.side = context_.side;
  FuzzyLawParams p;
  ParamReader r(params, why);
  r.get("angle_low_center", &prof.angle_low.center).get("angle_low_width", &prof.angle_low.width)
      .get("angle_middle_center", &prof.angle_middle.center).get("angle_middle_width", &prof.angle_middle.width)
      .get("angle_high_center", &prof.angle_high.center).get("angle_high_width", &prof.angle_high.width)
      .get("torque_negative_center", &prof.torque_negative.center).get("torque_negative_width", &prof.torque_negative.width)
      .get("torque_neutral_center", &prof.torque_neutral.center).get("torque_neutral_width", &prof.torque_neutral.width)
      .get("torque_positive_center", &prof.torque_positive.center).get("torque_positive_width", &prof.torque_positive.width);
  if (!r.ok()) return false;
  p.fis = makeSystem(prof);
  static const char* const kSteer[5] = {"sharp_right", "gentle_right", "straight", "gentle_left", "sharp_left"};
  static const char* const kSteerName[5] = {"SharpRight", "GentleRight", "Straight", "GentleLeft", "SharpLeft"};
  for (int k = 0; k < 5; ++k) {
    p.fis.steer[k].name = kSteerName[k];
    r.get(std::string("steer_") + kSteer[k] + "_center", &p.fis.steer[k].center)
        .get(std::string("steer_") + kSteer[k] + "_width", &p.fis.steer[k].width);
  }
  double universe = 0.0;
  r.get("steer_universe", &universe);
  static const char* const kAngle[3] = {"low", "middle", "high"};
  static const char* const kTorque[3] = {"negative", "neutral", "positive"};
  for (int a = 0; a < 3; ++a)
    for (int t = 0; t < 3; ++t) r.get(std::string("rule_") + kAngle[a] + "_" + kTorque[t], &p.fis.rules[a][t]);
  MiddleAdaptationParams& ad = p.adaptation;
  r.get("adapt_middle", &ad.enabled).get("adapt_time_constant", &ad.time_constant).get("adapt_max_offset", &ad.max_offset)
      .get("adapt_max_turn_rate", &ad.max_turn_rate).get("adapt_min_push", &ad.min_push)
      .get("adapt_hold_time", &ad.hold_time).get("turn_time_constant", &p.turn_time_constant);
  if (!r.ok()) return false;
  p.fis.steer_min = -universe;
  p.fis.steer_max = universe;
  p.fis.steer_limit = std::min(90.0, universe);
  if (context_.side == Side::Left) p.fis.rules = mirrorRules(p.fis.rules);  // the table is written for a right arm
  return configure(p, why);
}

bool FuzzyLaw::configure(const FuzzyLawParams& params, std::string* why) {
  const std::string bad = validate(params);
  if (!bad.empty()) {
    if (why) *why = bad;
    return false;
  }
  engine_.configure(params.fis);
  adaptation_.configure(params.adaptation, params.fis.angle[MIDDLE].center);
  p_ = params;
  return true;
}

void FuzzyLaw::describe(SteeringReport* report) const {
  report->middle_centre_deg = adaptation_.centre();
  report->middle_offset_deg = adaptation_.offset();
  report->adaptation = p_.adaptation.enabled;
}

double FuzzyLaw::turnRate(const SteeringInput& in, double dt, SteeringReport* report) {
  describe(report);
  if (!in.angle_valid || !std::isfinite(in.angle_deg)) {
    report->note = "abduction invalid: straight only";
    turn_smoothed_ = 0.0;  // straight at once, as without the smoothing: vision loss must not keep a turn
    return 0.0;
  }
  // the terms as calibrated, moved by what the adaptation learnt (0 while it is off)
  report->fuzzy = engine_.infer(in.torque, in.angle_deg - adaptation_.offset());
  double w = report->fuzzy.valid ? report->fuzzy.turn_rate_dps * M_PI / 180.0 : 0.0;  // the engine's universe is deg/s
  if (p_.turn_time_constant > 0.0 && std::isfinite(w)) {  // exact for a rate held over dt
    turn_smoothed_ += (1.0 - std::exp(-dt / p_.turn_time_constant)) * (w - turn_smoothed_);
    w = turn_smoothed_;
  }
  if (report->fuzzy.valid) {  // learns from this period for the next one, on what will be commanded
    const double limited = std::max(-in.turn_limit, std::min(in.turn_limit, w));
    adaptation_.step(engine_.system().angle, in.angle_deg, in.push_force, limited * 180.0 / M_PI, dt);
    report->adapting = adaptation_.learning();
  }
  return std::isfinite(w) ? w : 0.0;
}

std::string FuzzyLaw::resetLearning() {
  const double was = adaptation_.offset();
  adaptation_.reset();
  std::ostringstream m;
  m << "abduction terms back to the calibration (the adaptation had moved them " << was << " deg)";
  return m.str();
}

FW_REGISTER_STEERING_LAW(FuzzyLaw, "fuzzy")

}  // namespace core
}  // namespace fuzzy_walker
