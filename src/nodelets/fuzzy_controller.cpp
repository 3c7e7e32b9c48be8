// The paper's controller: v from the push force through L(s), omega from fuzzy(torque, abduction). The steering
// law is switchable live (controller: fuzzy | admittance) so one session can A/B both on cmd/vel.
#include <pluginlib/class_list_macros.hpp>
#include <sstream>
#include <std_srvs/Trigger.h>

#include "fuzzy_walker/Abduction.h"
#include "fuzzy_walker/FuzzyControllerConfig.h"
#include "fuzzy_walker/core/abduction.h"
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
    abduction_sub_ = getNodeHandle().subscribe("intent/abduction", 5, &FuzzyControllerNodelet::abductionCb, this,
                                                ros::TransportHints().tcpNoDelay());
    // a new participant or session on the same launch: the calibrated terms back, the adaptation stays on
    reset_srv_ = getPrivateNodeHandle().advertiseService("reset_adaptation", &FuzzyControllerNodelet::resetAdaptation, this);
    start();
  }

  bool resetAdaptation(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    const double was = controller_.adaptation().offset();
    controller_.resetAdaptation();
    res.success = true;
    std::ostringstream m;
    m << "abduction terms back to the calibration (the adaptation had moved them " << was << " deg)";
    res.message = m.str();
    NODELET_INFO("fuzzy_controller: %s", res.message.c_str());
    return true;
  }

  bool apply(const FuzzyControllerConfig& c, std::string* why) override {
    core::SteeringLaw law;
    if (!core::parseSteeringLaw(c.controller, &law)) {
      *why = "controller must be 'fuzzy' or 'admittance' (got '" + c.controller + "')";
      return false;
    }
    const core::FuzzySystem f = fuzzySystem(c, side_);
    if (!controller_.configure(fuzzyControllerParams(c), f, why)) return false;
    if (law != controller_.law()) {
      NODELET_INFO("fuzzy_controller: steering law now %s", c.controller.c_str());
      controller_.reset();  // the two laws keep different state; start the new one from rest
    }
    controller_.setLaw(law);
    return true;
  }

  void abductionCb(const Abduction::ConstPtr& msg) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);  // the step reads it from the F/T callback
    abduction_ = msg;
    abduction_received_ = guardNow();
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
