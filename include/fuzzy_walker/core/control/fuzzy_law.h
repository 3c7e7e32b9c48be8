#pragma once
// The paper's steering law: a Mamdani fuzzy system over the handle torque (Negative / Neutral / Positive) and the
// working arm's shoulder abduction (Low / Middle / High), nine rules, five steering terms (fuzzy_engine.h), with
// two optional parts off by default: the online adaptation of the Middle term (middle_adaptation.h) and a
// first-order smoothing of the turn rate. Without a valid abduction it steers straight: never from the torque
// alone, which under one hand carries the push's lever arm.
#include "fuzzy_walker/core/control/fuzzy_engine.h"
#include "fuzzy_walker/core/control/middle_adaptation.h"
#include "fuzzy_walker/core/control/steering_law.h"

namespace fuzzy_walker {
namespace core {

struct FuzzyLawParams {
  FuzzySystem fis;                    // terms and rules as in force (already mirrored for a left arm)
  MiddleAdaptationParams adaptation;  // off by default
  /// [s] first-order smoothing of the turn rate; 0, the paper's law, passes it through. The fuzzy output follows
  /// every flicker of the abduction at once, where A(s) gives the torque law inertia.
  double turn_time_constant{0.0};
};
/// Empty when usable, else why not.
std::string validate(const FuzzyLawParams& p);

class FuzzyLaw : public SteeringLaw {
 public:
  explicit FuzzyLaw(const SteeringContext& context = SteeringContext());
  const char* name() const override { return "fuzzy"; }
  /// Keys (FuzzyController.cfg): angle_{low,middle,high}_{center,width} [deg], torque_{negative,neutral,
  /// positive}_{center,width} [N m], steer_{sharp_right,gentle_right,straight,gentle_left,sharp_left}_{center,width}
  /// and steer_universe [deg/s], rule_{low,middle,high}_{negative,neutral,positive} (0-4, SharpRight..SharpLeft,
  /// written for a right arm and mirrored here for a left one), adapt_middle, adapt_{time_constant [s],
  /// max_offset [deg], max_turn_rate [deg/s], min_push [N], hold_time [s]}, turn_time_constant [s].
  bool configure(const ParamSource& params, std::string* why) override;
  bool configure(const FuzzyLawParams& params, std::string* why);
  double turnRate(const SteeringInput& in, double dt, SteeringReport* report) override;
  void reset() override { turn_smoothed_ = 0.0; }
  std::string resetLearning() override;
  /// The standing part of the report (the Middle centre in force, the adaptation), filled every period.
  void describe(SteeringReport* report) const override;
  const FuzzyLawParams& params() const { return p_; }
  const FuzzyEngine& engine() const { return engine_; }
  const MiddleAdaptation& adaptation() const { return adaptation_; }

 private:
  SteeringContext context_;
  FuzzyLawParams p_;
  FuzzyEngine engine_;
  MiddleAdaptation adaptation_;
  double turn_smoothed_{0.0};  // [rad/s] the turn rate after turn_time_constant
};

}  // namespace core
}  // namespace fuzzy_walker
