// Abduction estimator: shoulder abduction of the working arm from each skeleton, with a moving average.
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include <boost/thread/recursive_mutex.hpp>
#include <memory>
#include <pluginlib/class_list_macros.hpp>

#include "fuzzy_walker/Abduction.h"
#include "fuzzy_walker/AbductionConfig.h"
#include "fuzzy_walker/Skeleton.h"
#include "fuzzy_walker/core/abduction.h"
#include "fuzzy_walker/core/filters.h"
#include "fuzzy_walker/ros/conversions.h"

namespace fuzzy_walker {

class AbductionEstimatorNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string side;
    pnh.param<std::string>("side", side, "right");
    if (!core::parseSide(side, &side_)) {
      NODELET_FATAL("abduction_estimator: side must be 'right' or 'left' (got '%s'); not starting", side.c_str());
      return;
    }
    pub_ = nh.advertise<Abduction>("intent/abduction", 5);
    server_ = std::make_shared<dynamic_reconfigure::Server<AbductionConfig>>(config_mutex_, pnh);
    server_->setCallback([this](AbductionConfig& c, uint32_t) {
      config_ = c;
      if (filter_.window() != static_cast<std::size_t>(c.window)) filter_.setWindow(static_cast<std::size_t>(c.window));
    });
    sub_ = nh.subscribe("body/skeleton", 5, &AbductionEstimatorNodelet::skeletonCb, this);
  }

  void skeletonCb(const Skeleton::ConstPtr& msg) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    const core::AbductionResult r = core::shoulderAbduction(toCore(*msg), side_, config_.min_segment);
    Abduction::Ptr out(new Abduction);
    out->header = msg->header;
    out->side = core::sideName(side_);
    out->valid = r.valid;
    out->angle_raw_deg = r.angle_deg;
    if (r.valid) filter_.add(r.angle_deg);
    else filter_.reset();  // a gap: the average restarts rather than mixing old posture into the new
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
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::AbductionEstimatorNodelet, nodelet::Nodelet)
