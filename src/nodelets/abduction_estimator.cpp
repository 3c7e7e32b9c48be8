// Abduction estimator: shoulder abduction of the working arm from each skeleton, with a moving average.
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include <boost/thread/recursive_mutex.hpp>
#include <memory>
#include <pluginlib/class_list_macros.hpp>

#include "fuzzy_walker/Abduction.h"
#include "fuzzy_walker/AbductionConfig.h"
#include "fuzzy_walker/Skeleton.h"
#include "fuzzy_walker/core/body/abduction.h"
#include "fuzzy_walker/core/filters.h"
#include "fuzzy_walker/ros/conversions.h"
#include "fuzzy_walker/ros/working_side.h"

namespace fuzzy_walker {

class AbductionEstimatorNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string why;
    if (!readWorkingSide(nh, &side_, &why)) {
      NODELET_FATAL("abduction_estimator: %s; not starting", why.c_str());
      return;
    }
    NODELET_INFO("abduction_estimator: tracking the %s shoulder", core::sideName(side_));
    pub_ = nh.advertise<Abduction>("intent/abduction", 5);
    server_ = std::make_shared<dynamic_reconfigure::Server<AbductionConfig>>(config_mutex_, pnh);
    server_->setCallback([this](AbductionConfig& c, uint32_t) {
      config_ = c;
      if (filter_.window() != static_cast<std::size_t>(c.window)) filter_.setWindow(static_cast<std::size_t>(c.window));
    });
    sub_ = nh.subscribe("body/skeleton", 5, &AbductionEstimatorNodelet::skeletonCb, this, ros::TransportHints().tcpNoDelay());
    // the Camera entry of the walker's diagnostics: is the working side's shoulder, elbow and hip seen?
    updater_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    updater_->setHardwareID("camera");
    updater_->add("skeleton", this, &AbductionEstimatorNodelet::diagnose);
    diag_timer_ = nh.createSteadyTimer(ros::WallDuration(1.0), [this](const ros::SteadyTimerEvent&) { updater_->update(); });
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& d) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    const ros::SteadyTime now = ros::SteadyTime::now();
    const double span = last_diag_.isZero() ? 0.0 : (now - last_diag_).toSec();
    const double rate = span > 0 ? (skeletons_ - diag_skeletons_) / span : 0.0;
    const unsigned long n = skeletons_ - diag_skeletons_, valid = valid_ - diag_valid_;
    last_diag_ = now;
    diag_skeletons_ = skeletons_;
    diag_valid_ = valid_;
    const double valid_share = n > 0 ? static_cast<double>(valid) / n : 0.0;
    if (n == 0) d.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no skeletons");
    else if (valid == 0) d.summary(diagnostic_msgs::DiagnosticStatus::ERROR, std::string(core::sideName(side_)) + " shoulder, elbow or hip not seen");
    else if (rate < 15.0 || valid_share < 0.9) d.summary(diagnostic_msgs::DiagnosticStatus::WARN, "skeletons slow or often incomplete");
    else d.summary(diagnostic_msgs::DiagnosticStatus::OK, "tracking the " + std::string(core::sideName(side_)) + " shoulder");
    d.add("side", core::sideName(side_));
    d.addf("skeleton_rate_hz", "%.1f", rate);
    d.addf("valid_share", "%.2f", valid_share);
    d.addf("last_angle_deg", "%.1f", last_angle_);
  }

  void skeletonCb(const Skeleton::ConstPtr& msg) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    const core::AbductionResult r = core::shoulderAbduction(toCore(*msg), side_, config_.min_segment);
    Abduction::Ptr out(new Abduction);
    out->header = msg->header;
    out->side = core::sideName(side_);
    out->valid = r.valid;
    out->angle_raw_deg = r.angle_deg;
    ++skeletons_;
    if (r.valid) {
      ++valid_;
      filter_.add(r.angle_deg);
      last_angle_ = filter_.value();
    } else {
      filter_.reset();  // a gap: the average restarts rather than mixing old posture into the new
    }
    out->angle_deg = r.valid ? filter_.value() : 0.0;
    pub_.publish(Abduction::ConstPtr(out));
  }

  core::Side side_{core::Side::Right};
  core::MovingAverage filter_{5};
  boost::recursive_mutex config_mutex_;
  AbductionConfig config_;
  std::shared_ptr<dynamic_reconfigure::Server<AbductionConfig>> server_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::SteadyTimer diag_timer_;
  ros::SteadyTime last_diag_;
  unsigned long skeletons_{0}, valid_{0}, diag_skeletons_{0}, diag_valid_{0};
  double last_angle_{0.0};
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::AbductionEstimatorNodelet, nodelet::Nodelet)
