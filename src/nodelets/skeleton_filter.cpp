// Keypoint input: brings 3D BODY_18 skeletons into the walker frame and flags unusable joints.
#include <geometry_msgs/PointStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <memory>
#include <pluginlib/class_list_macros.hpp>

#include "fuzzy_walker/Skeleton.h"
#include "fuzzy_walker/core/body/keypoints.h"
#include "fuzzy_walker/ros/conversions.h"

namespace fuzzy_walker {

class SkeletonFilterNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("base_frame", base_frame_, "base_link");
    pnh.param("min_confidence", min_confidence_, 0.3);
    double max_jump;
    int reacquire;
    pnh.param("max_jump", max_jump, 0.25);
    pnh.param("reacquire", reacquire, 5);
    if (!(max_jump > 0.0) || reacquire < 1 || !(min_confidence_ >= 0.0 && min_confidence_ <= 1.0)) {
      NODELET_FATAL("skeleton_filter: max_jump > 0 m, reacquire >= 1, min_confidence in [0, 1]; not starting");
      return;
    }
    plausibility_.setLimits(max_jump, reacquire);
    tf_buffer_ = std::make_shared<tf2_ros::Buffer>();
    // on this nodelet's own queue: a dedicated listener thread polls its queue every 10 ms, even with no tf
    tf_listener_ = std::make_shared<tf2_ros::TransformListener>(*tf_buffer_, getNodeHandle(), false);
    pub_ = nh.advertise<Skeleton>("body/skeleton", 5);
    sub_ = nh.subscribe("body/skeleton_raw", 5, &SkeletonFilterNodelet::skeletonCb, this, ros::TransportHints().tcpNoDelay());
  }

  bool usable(const Keypoint3D& k) const {
    return k.valid && std::isfinite(k.position.x) && std::isfinite(k.position.y) && std::isfinite(k.position.z) &&
           k.confidence >= min_confidence_;
  }

  void skeletonCb(const Skeleton::ConstPtr& msg) {
    bool consistent = msg->header.frame_id == base_frame_;
    for (const Keypoint3D& k : msg->keypoints) consistent = consistent && (k.valid == usable(k));
    Skeleton::Ptr out;
    if (!consistent) {
      out.reset(new Skeleton(*msg));
      out->header.frame_id = base_frame_;
      geometry_msgs::TransformStamped t;
      const bool transform = msg->header.frame_id != base_frame_;
      if (transform) {
        try {
          t = tf_buffer_->lookupTransform(base_frame_, msg->header.frame_id, ros::Time(0));
        } catch (const tf2::TransformException& e) {
          NODELET_WARN_THROTTLE(1.0, "skeleton_filter: no transform %s <- %s (%s); skeleton dropped", base_frame_.c_str(),
                                msg->header.frame_id.c_str(), e.what());
          return;
        }
      }
      for (Keypoint3D& k : out->keypoints) {
        k.valid = usable(k);
        if (k.valid && transform) tf2::doTransform(k.position, k.position, t);
      }
    }
    // frame-to-frame plausibility, in the walker frame
    const Skeleton& current = out ? *out : *msg;
    core::Skeleton3 s = toCore(current);
    if (plausibility_.apply(&s) > 0) {
      if (!out) out.reset(new Skeleton(*msg));
      for (int j = 0; j < core::BODY18_COUNT; ++j) out->keypoints[j].valid = s[j].valid;
    }
    if (out) pub_.publish(Skeleton::ConstPtr(out));
    else pub_.publish(msg);  // already what downstream needs: forward the same message, no copy
  }

  std::string base_frame_;
  double min_confidence_{0.3};
  core::PlausibilityFilter plausibility_;
  std::shared_ptr<tf2_ros::Buffer> tf_buffer_;
  std::shared_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::SkeletonFilterNodelet, nodelet::Nodelet)
