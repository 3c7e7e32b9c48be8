// The cfg files against the core: the defaults are the paper's, and every range a cfg offers is one the core
// accepts (a user can never dial in a value the core then refuses), and, for the safety limits, exactly the
// core's safe ranges. Links the generated Config classes (dynamic_reconfigure), not a ROS graph.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "fuzzy_walker/AdmittanceConfig.h"
#include "fuzzy_walker/FuzzyControllerConfig.h"
#include "fuzzy_walker/HandleConfig.h"
#include "fuzzy_walker/SafetyConfig.h"
#include "fuzzy_walker/core/control/admittance_law.h"
#include "fuzzy_walker/core/control/fuzzy_law.h"
#include "fuzzy_walker/core/control/user_profile.h"
#include "fuzzy_walker/core/control/walker_controller.h"
#include "fuzzy_walker/core/safety/supervisor.h"
#include "fuzzy_walker/ros/config_params.h"
#include "fuzzy_walker/ros/conversions.h"

using namespace fuzzy_walker;

namespace {

// `c` with one parameter set to its value in `from` (the cfg's min or max config)
template <class Config>
Config withParam(const Config& c, const Config& from, const std::string& name) {
  Config out = c;
  for (const auto& d : Config::__getParamDescriptions__()) {
    if (d->name != name) continue;
    dynamic_reconfigure::Config msg;
    d->toMessage(msg, from);
    d->fromMessage(msg, out);
  }
  return out;
}

template <class Config>
std::vector<std::string> names() {
  std::vector<std::string> n;
  for (const auto& d : Config::__getParamDescriptions__()) n.push_back(d->name);
  return n;
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The controller and the named law from one config, as ControllerNodelet::apply builds them.
template <class Config>
bool build(const Config& c, const std::string& law, core::WalkerController* wc, std::string* why,
           core::Side side = core::Side::Right) {
  const ConfigParams<Config> p(c);
  core::WalkerControllerParams wp;
  if (!core::readWalkerControllerParams(p, &wp, why) || !wc->configure(wp, why)) return false;
  core::SteeringContext context;
  context.side = side;
  std::shared_ptr<core::SteeringLaw> l(core::makeSteeringLaw(law, context));
  if (!l) {
    *why = "no law " + law;
    return false;
  }
  if (!l->configure(p, why)) return false;
  wc->setLaw(l);
  return true;
}

// The fuzzy law's parameters as the config gives them (FAILs the test when it refuses them).
core::FuzzyLawParams fuzzyParams(const FuzzyControllerConfig& c, core::Side side = core::Side::Right) {
  core::SteeringContext context;
  context.side = side;
  core::FuzzyLaw law(context);
  std::string why;
  EXPECT_TRUE(law.configure(ConfigParams<FuzzyControllerConfig>(c), &why)) << why;
  return law.params();
}

}  // namespace

TEST(FuzzyControllerCfg, DefaultsAreThePapersUserFiveAndRuleTable) {
  const FuzzyControllerConfig d = FuzzyControllerConfig::__getDefault__();
  const core::FuzzySystem f = fuzzyParams(d).fis;
  EXPECT_EQ(f.rules, core::paperRules());
  core::UserProfile p;
  ASSERT_TRUE(core::paperProfile(5, &p));
  const core::FuzzySystem paper = core::makeSystem(p);
  EXPECT_NEAR(f.angle[core::LOW].center, paper.angle[core::LOW].center, 1e-9);
  EXPECT_NEAR(f.angle[core::HIGH].center, paper.angle[core::HIGH].center, 1e-9);
  EXPECT_NEAR(f.angle[core::MIDDLE].width, paper.angle[core::MIDDLE].width, 1e-4);
  EXPECT_NEAR(f.torque[core::POSITIVE].center, paper.torque[core::POSITIVE].center, 1e-9);
  for (int k = 0; k < 5; ++k) {
    EXPECT_DOUBLE_EQ(f.steer[k].center, paper.steer[k].center);
    EXPECT_DOUBLE_EQ(f.steer[k].width, paper.steer[k].width);
    EXPECT_EQ(f.steer[k].name, paper.steer[k].name);
  }
  EXPECT_DOUBLE_EQ(f.steer_max, paper.steer_max);
  EXPECT_DOUBLE_EQ(f.steer_limit, paper.steer_limit);
  EXPECT_TRUE(core::validate(f).empty()) << core::validate(f);
  EXPECT_EQ(fuzzyParams(d, core::Side::Left).fis.rules, core::mirrorRules(core::paperRules()));
  EXPECT_DOUBLE_EQ(fuzzyParams(d).turn_time_constant, core::FuzzyLawParams().turn_time_constant);
}

TEST(FuzzyControllerCfg, EveryWidthLimitAndAdmittanceTheCfgOffersIsAccepted) {
  const FuzzyControllerConfig d = FuzzyControllerConfig::__getDefault__();
  int checked = 0;
  for (const std::string& n : names<FuzzyControllerConfig>()) {
    // the centres and the universe are ordered against each other; the rest stand alone
    // the string enums (controller, torque_source) have no range: their values are checked below
    if (endsWith(n, "_center") || n == "steer_universe" || n == "controller" || n == "torque_source") continue;
    for (const auto* bound : {"min", "max"}) {
      const FuzzyControllerConfig c = withParam(d, std::string(bound) == "min" ? FuzzyControllerConfig::__getMin__()
                                                                               : FuzzyControllerConfig::__getMax__(), n);
      core::WalkerController wc;
      std::string why;
      EXPECT_TRUE(build(c, "fuzzy", &wc, &why)) << n << " at its cfg " << bound << " is refused by the core: " << why;
      EXPECT_TRUE(build(c, "admittance", &wc, &why)) << n << " at its cfg " << bound << " is refused by the core: " << why;
      ++checked;
    }
  }
  EXPECT_GT(checked, 40);
  // and what the cfg's width minimum excludes, the core refuses: a width of 0
  FuzzyControllerConfig zero = d;
  zero.angle_middle_width = 0.0;
  core::FuzzyLaw law;
  std::string why;
  EXPECT_FALSE(law.configure(ConfigParams<FuzzyControllerConfig>(zero), &why));
}

// One name per concept: each adapt_* key reaches its core::MiddleAdaptationParams field, and the cfg's defaults
// are the core's (off, so a profile run as published is the paper's law).
TEST(FuzzyControllerCfg, AdaptationKeysAreTheCores) {
  const FuzzyControllerConfig d = FuzzyControllerConfig::__getDefault__();
  const core::MiddleAdaptationParams core_default, from_cfg = fuzzyParams(d).adaptation;
  EXPECT_FALSE(from_cfg.enabled);
  EXPECT_EQ(from_cfg.enabled, core_default.enabled);
  EXPECT_DOUBLE_EQ(from_cfg.time_constant, core_default.time_constant);
  EXPECT_DOUBLE_EQ(from_cfg.max_offset, core_default.max_offset);
  EXPECT_DOUBLE_EQ(from_cfg.max_turn_rate, core_default.max_turn_rate);
  EXPECT_DOUBLE_EQ(from_cfg.min_push, core_default.min_push);
  EXPECT_DOUBLE_EQ(from_cfg.hold_time, core_default.hold_time);
  FuzzyControllerConfig c = d;
  c.adapt_middle = true;
  c.adapt_time_constant = 11.0;
  c.adapt_max_offset = 2.5;
  c.adapt_max_turn_rate = 7.0;
  c.adapt_min_push = 3.0;
  c.adapt_hold_time = 0.5;
  const core::MiddleAdaptationParams p = fuzzyParams(c).adaptation;
  EXPECT_TRUE(p.enabled);
  EXPECT_DOUBLE_EQ(p.time_constant, 11.0);
  EXPECT_DOUBLE_EQ(p.max_offset, 2.5);
  EXPECT_DOUBLE_EQ(p.max_turn_rate, 7.0);
  EXPECT_DOUBLE_EQ(p.min_push, 3.0);
  EXPECT_DOUBLE_EQ(p.hold_time, 0.5);
}

TEST(AdmittanceCfg, EveryRangeIsAccepted) {
  const AdmittanceConfig d = AdmittanceConfig::__getDefault__();
  for (const std::string& n : names<AdmittanceConfig>())
    for (const auto& bound : {AdmittanceConfig::__getMin__(), AdmittanceConfig::__getMax__()}) {
      if (n == "torque_source") continue;  // a string enum: its values are checked below
      core::WalkerController wc;
      std::string why;
      EXPECT_TRUE(build(withParam(d, bound, n), "admittance", &wc, &why)) << n << ": " << why;
    }
}

// The baseline's config carries only what the admittance law and the controller read: it cannot configure the
// fuzzy law, and says which key it lacks.
TEST(AdmittanceCfg, CarriesNoFuzzyConfiguration) {
  core::WalkerController wc;
  std::string why;
  EXPECT_FALSE(build(AdmittanceConfig::__getDefault__(), "fuzzy", &wc, &why));
  EXPECT_NE(why.find("missing parameter angle_"), std::string::npos) << why;
  core::AdmittanceLaw law;
  ASSERT_TRUE(law.configure(ConfigParams<AdmittanceConfig>(AdmittanceConfig::__getDefault__()), &why)) << why;
  EXPECT_DOUBLE_EQ(law.params().mass, 0.75);
  EXPECT_DOUBLE_EQ(law.params().damping, 6.0);
  EXPECT_DOUBLE_EQ(law.params().stiffness, 6.0);
}

// Every value the torque_source enum offers is one the core takes, the paper's is the default, and a name the
// core does not know is refused (a dynparam client can send any string).
template <class Config>
void checkTorqueSource() {
  Config c = Config::__getDefault__();
  EXPECT_EQ(c.torque_source, "sensor");
  for (const char* v : {"sensor", "grip"}) {
    c.torque_source = v;
    core::WalkerController wc;
    std::string why;
    EXPECT_TRUE(build(c, "admittance", &wc, &why)) << v << ": " << why;
    EXPECT_STREQ(core::torqueSourceName(wc.params().torque_source), v);
  }
  c.torque_source = "wrist";
  core::WalkerController wc;
  std::string why;
  EXPECT_FALSE(build(c, "admittance", &wc, &why));
  EXPECT_NE(why.find("torque_source"), std::string::npos) << why;
}

TEST(FuzzyControllerCfg, TorqueSourceValuesAreTheCores) { checkTorqueSource<FuzzyControllerConfig>(); }

TEST(AdmittanceCfg, TorqueSourceValuesAreTheCores) { checkTorqueSource<AdmittanceConfig>(); }

// The controller's live choice of law is any registered name: the cfg's enum offers exactly those it builds.
TEST(FuzzyControllerCfg, EveryLawTheEnumOffersIsRegistered) {
  for (const char* law : {"fuzzy", "admittance"}) {
    FuzzyControllerConfig c = FuzzyControllerConfig::__getDefault__();
    c.controller = law;
    core::WalkerController wc;
    std::string why;
    EXPECT_TRUE(build(c, c.controller, &wc, &why)) << law << ": " << why;
    EXPECT_STREQ(wc.law()->name(), law);
  }
}

TEST(SafetyCfg, RangesAreExactlyTheCoresSafeRanges) {
  const SafetyConfig d = SafetyConfig::__getDefault__();
  ASSERT_TRUE(core::validate(safetyParams(d)).empty()) << core::validate(safetyParams(d));
  for (const std::string& n : names<SafetyConfig>()) {
    for (bool at_max : {false, true}) {
      SafetyConfig c = withParam(d, at_max ? SafetyConfig::__getMax__() : SafetyConfig::__getMin__(), n);
      // the one relation between limits: the degraded speed is at most the ordinary one
      if (n == "degraded_max_linear") c.max_linear = std::max(c.max_linear, c.degraded_max_linear);
      if (n == "max_linear") c.degraded_max_linear = std::min(c.degraded_max_linear, c.max_linear);
      EXPECT_TRUE(core::validate(safetyParams(c)).empty()) << n << (at_max ? " at max: " : " at min: ") << core::validate(safetyParams(c));
      // just outside the cfg's range the core refuses: the two ranges are the same
      const double bound = [&] {
        boost::any v;
        for (const auto& desc : SafetyConfig::__getParamDescriptions__())
          if (desc->name == n) desc->getValue(c, v);
        return boost::any_cast<double>(v);
      }();
      const double outside = at_max ? bound + 1e-6 * std::max(1.0, std::fabs(bound)) : bound - 1e-6 * std::max(1.0, std::fabs(bound));
      dynamic_reconfigure::Config msg;
      dynamic_reconfigure::DoubleParameter dp;
      dp.name = n;
      dp.value = outside;
      msg.doubles.push_back(dp);
      SafetyConfig beyond = c;
      for (const auto& desc : SafetyConfig::__getParamDescriptions__())
        if (desc->name == n) desc->fromMessage(msg, beyond);
      if (n == "degraded_max_linear" && at_max) continue;  // its own ceiling is max_linear's
      EXPECT_FALSE(core::validate(safetyParams(beyond)).empty()) << n << " just outside its cfg range is accepted by the core";
    }
  }
}

// One default per parameter: the core structs' defaults (what a test or a tool gets without a cfg) are the cfg's.
TEST(Defaults, TheCoreStructsDefaultsAreTheCfgFiles) {
  const core::SafetyParams core_safety, cfg_safety = safetyParams(SafetyConfig::__getDefault__());
  EXPECT_DOUBLE_EQ(core_safety.deadman_force, cfg_safety.deadman_force);
  EXPECT_DOUBLE_EQ(core_safety.deadman_hold, cfg_safety.deadman_hold);
  EXPECT_DOUBLE_EQ(core_safety.ft_timeout, cfg_safety.ft_timeout);
  EXPECT_DOUBLE_EQ(core_safety.vision_timeout, cfg_safety.vision_timeout);
  EXPECT_DOUBLE_EQ(core_safety.base_timeout, cfg_safety.base_timeout);
  EXPECT_DOUBLE_EQ(core_safety.max_linear, cfg_safety.max_linear);
  EXPECT_DOUBLE_EQ(core_safety.max_reverse, cfg_safety.max_reverse);
  EXPECT_NEAR(core_safety.max_angular, cfg_safety.max_angular, 1e-12);
  EXPECT_DOUBLE_EQ(core_safety.degraded_max_linear, cfg_safety.degraded_max_linear);
  EXPECT_DOUBLE_EQ(core_safety.linear_accel, cfg_safety.linear_accel);
  EXPECT_DOUBLE_EQ(core_safety.linear_decel, cfg_safety.linear_decel);
  EXPECT_DOUBLE_EQ(core_safety.linear_jerk, cfg_safety.linear_jerk);
  EXPECT_NEAR(core_safety.angular_accel, cfg_safety.angular_accel, 1e-12);
  EXPECT_DOUBLE_EQ(core_safety.fault_linear_decel, cfg_safety.fault_linear_decel);
  EXPECT_NEAR(core_safety.fault_angular_decel, cfg_safety.fault_angular_decel, 1e-12);
  EXPECT_DOUBLE_EQ(core_safety.max_push, cfg_safety.max_push);
  EXPECT_DOUBLE_EQ(core_safety.max_load, cfg_safety.max_load);
  EXPECT_DOUBLE_EQ(core_safety.max_load_rate, cfg_safety.max_load_rate);

  const HandleConfig h = HandleConfig::__getDefault__();
  const core::ContactParams c;
  EXPECT_DOUBLE_EQ(c.load_weight, h.contact_load_weight);
  EXPECT_DOUBLE_EQ(c.max_lean, h.contact_max_lean);
  EXPECT_DOUBLE_EQ(c.hold_effort, h.contact_hold_effort);
  EXPECT_DOUBLE_EQ(c.doubt_effort, h.contact_doubt_effort);
  EXPECT_DOUBLE_EQ(c.drop_rate, h.contact_drop_rate);
  EXPECT_DOUBLE_EQ(c.rate_window, h.contact_rate_window);
  EXPECT_DOUBLE_EQ(c.release_time, h.contact_release_time);
  EXPECT_DOUBLE_EQ(c.hold_time, h.contact_hold_time);

  for (const auto& both : {std::make_pair(std::string("FuzzyController"), true), std::make_pair(std::string("Admittance"), false)}) {
    core::WalkerControllerParams from_cfg;
    std::string why;
    const bool ok = both.second
                        ? core::readWalkerControllerParams(ConfigParams<FuzzyControllerConfig>(FuzzyControllerConfig::__getDefault__()), &from_cfg, &why)
                        : core::readWalkerControllerParams(ConfigParams<AdmittanceConfig>(AdmittanceConfig::__getDefault__()), &from_cfg, &why);
    ASSERT_TRUE(ok) << both.first << ": " << why;
    const core::WalkerControllerParams core_wc;
    EXPECT_DOUBLE_EQ(core_wc.linear.mass, from_cfg.linear.mass) << both.first;
    EXPECT_DOUBLE_EQ(core_wc.linear.damping, from_cfg.linear.damping) << both.first;
    EXPECT_DOUBLE_EQ(core_wc.linear.stiffness, from_cfg.linear.stiffness) << both.first;
    EXPECT_EQ(core_wc.torque_window, from_cfg.torque_window) << both.first;
    EXPECT_DOUBLE_EQ(core_wc.max_linear, from_cfg.max_linear) << both.first;
    EXPECT_DOUBLE_EQ(core_wc.max_reverse, from_cfg.max_reverse) << both.first;
    EXPECT_NEAR(core_wc.max_angular, from_cfg.max_angular, 1e-12) << both.first;
    EXPECT_EQ(core_wc.torque_source, from_cfg.torque_source) << both.first;
  }
  core::AdmittanceLaw cfg_law;
  std::string why;
  ASSERT_TRUE(cfg_law.configure(ConfigParams<AdmittanceConfig>(AdmittanceConfig::__getDefault__()), &why)) << why;
  const core::AdmittanceLaw core_law;
  EXPECT_DOUBLE_EQ(core_law.params().mass, cfg_law.params().mass);
  EXPECT_DOUBLE_EQ(core_law.params().damping, cfg_law.params().damping);
  EXPECT_DOUBLE_EQ(core_law.params().stiffness, cfg_law.params().stiffness);
}
