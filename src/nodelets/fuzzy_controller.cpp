// The paper's controller: v from the push force through L(s), omega from the steering law in force: the fuzzy law
// over torque and abduction (core::FuzzyLaw), or any registered law by its name (`controller`: fuzzy |
// admittance), switchable live so one session can A/B them on cmd/vel.
#include <pluginlib/class_list_macros.hpp>
#include <std_srvs/Trigger.h>

#include "fuzzy_walker/Abduction.h"
#include "fuzzy_walker/FuzzyControllerConfig.h"
#include "fuzzy_walker/core/body/abduction.h"
#include "fuzzy_walker/ros/controller_nodelet.h"
#include "fuzzy_walker/ros/conversions.h"
#include "fuzzy_walker/ros/working_side.h"

namespace fuzzy_walker {

class FuzzyControllerNodelet : public ControllerNodelet<FuzzyControllerConfig> {
 public:
  ~FuzzyControllerNodelet() override { stopControl(); }  // complete() reads abduction_ from the control thread

 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string why;
    pnh.param("abduction_timeout", abduction_timeout_, 0.2);
    if (!readWorkingSide(getNodeHandle(), &side_, &why)) {
      NODELET_FATAL("fuzzy_controller: %s; not starting", why.c_str());
      return;
    }
    if (!std::isfinite(abduction_timeout_) || abduction_timeout_ <= 0.0) {
      NODELET_FATAL("fuzzy_controller: abduction_timeout must be > 0 s; not starting");
      return;
    }
    NODELET_INFO("fuzzy_controller: %s working arm%s", core::sideName(side_),
                 side_ == core::Side::Left ? " (rule table mirrored)" : "");
    law_context_.side = side_;
    abduction_sub_ = getNodeHandle().subscribe("intent/abduction", 5, &FuzzyControllerNodelet::abductionCb, this,
                                                ros::TransportHints().tcpNoDelay());
    // a new participant or session on the same launch: the calibrated terms back, the adaptation stays on
    reset_srv_ = getPrivateNodeHandle().advertiseService("reset_adaptation", &FuzzyControllerNodelet::resetAdaptation, this);
    start();
  }

  bool resetAdaptation(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    res.success = true;
    res.message = resetLearning();
    NODELET_INFO("fuzzy_controller: %s", res.message.c_str());
    return true;
  }

  std::string lawName(const FuzzyControllerConfig& c) const override { return c.controller; }

  void abductionCb(const Abduction::ConstPtr& msg) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);  // the step reads it from the F/T callback
    abduction_ = msg;
    abduction_received_ = watchdogNow();
    abduction_mark_ = markCallback(abduction_received_);
  }

  void complete(core::ControlInput* in, double now, double tick_lateness) override {
    const double lateness = std::max(tick_lateness, stallSince(abduction_mark_));
    in->angle_valid = abduction_ && abduction_->valid && freshWithin(now, abduction_received_, lateness, abduction_timeout_);
    if (in->angle_valid) in->angle_deg = abduction_->angle_deg;
  }

  std::string commandTopic() const override { return "cmd/vel"; }
  std::string stateTopic() const override { return "controller/state"; }

  core::Side side_{core::Side::Right};
  double abduction_timeout_{0.2};
  Abduction::ConstPtr abduction_;
  double abduction_received_{0.0};
  double abduction_mark_{0.0};  // the stall total when the abduction arrived
  ros::Subscriber abduction_sub_;
  ros::ServiceServer reset_srv_;
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::FuzzyControllerNodelet, nodelet::Nodelet)
