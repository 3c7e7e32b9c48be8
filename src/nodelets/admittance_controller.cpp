// The conventional controller (paper, after Sierra et al.): v from the push force through L(s), omega from the
// handle torque through A(s) (core::AdmittanceLaw). Publishes cmd/admittance, so the baseline can be recorded
// beside the fuzzy command; it runs only while that (or its state) has a subscriber.
#include <pluginlib/class_list_macros.hpp>

#include "fuzzy_walker/AdmittanceConfig.h"
#include "fuzzy_walker/ros/controller_nodelet.h"

namespace fuzzy_walker {

class AdmittanceControllerNodelet : public ControllerNodelet<AdmittanceConfig> {
 private:
  void onInit() override { start(); }
  std::string lawName(const AdmittanceConfig&) const override { return "admittance"; }
  std::string commandTopic() const override { return "cmd/admittance"; }
  std::string stateTopic() const override { return "controller/admittance_state"; }
  // Nothing in the walker's graph reads the baseline's command (the supervisor takes cmd/vel): it steps only
  // while a recording or a tool subscribes, instead of 50 steps a second for nobody.
  bool lazy() const override { return true; }
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::AdmittanceControllerNodelet, nodelet::Nodelet)
