// ZED ROS 1 wrapper v3.x input: zed_interfaces/ObjectsStamped (BODY_18 skeletons) to one person's Skeleton in
// the walker frame. Built only when a zed_interfaces package is found; wire-compatible with the v3.x messages.
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <zed_interfaces/ObjectsStamped.h>

#include <cmath>
#include <memory>
#include <pluginlib/class_list_macros.hpp>
#include <vector>

#include "fuzzy_walker/Skeleton.h"
#include "fuzzy_walker/core/body/keypoints.h"

namespace fuzzy_walker {

class ZedBodyInputNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    double margin;
    pnh.param<std::string>("base_frame", base_frame_, "base_link");
    pnh.param<std::string>("position_frame", position_frame_, "");
    pnh.param("keep_margin", margin, 0.3);
    selector_ = core::PersonSelector(margin);
    tf_buffer_ = std::make_shared<tf2_ros::Buffer>();
    // on this nodelet's own queue: a dedicated listener thread polls its queue every 10 ms, even with no tf
    tf_listener_ = std::make_shared<tf2_ros::TransformListener>(*tf_buffer_, getNodeHandle(), false);
    pub_ = nh.advertise<Skeleton>("body/skeleton_raw", 5);
    sub_ = nh.subscribe("zed/objects", 2, &ZedBodyInputNodelet::objectsCb, this, ros::TransportHints().tcpNoDelay());
  }

  void objectsCb(const zed_interfaces::ObjectsStamped::ConstPtr& msg) {
    // The v3.8 wrapper stamps the camera frame, its .msg comments say "world frame"; ~position_frame
    // overrides the frame the positions are read in until that is verified on the walker.
    const std::string frame = position_frame_.empty() ? msg->header.frame_id : position_frame_;
    geometry_msgs::TransformStamped t;
    try {
      t = tf_buffer_->lookupTransform(base_frame_, frame, ros::Time(0));
    } catch (const tf2::TransformException& e) {
      NODELET_WARN_THROTTLE(1.0, "zed_body_input: no transform %s <- %s (%s)", base_frame_.c_str(), frame.c_str(), e.what());
      return;
    }
    std::vector<core::Skeleton3> people;
    std::vector<int> ids;
    std::vector<double> confidence;
    for (const zed_interfaces::Object& o : msg->objects) {
      if (!o.skeleton_available) continue;
      core::Skeleton3 s;
      for (int j = 0; j < core::BODY18_COUNT; ++j) {
        const auto& kp = o.skeleton_3d.keypoints[j].kp;
        geometry_msgs::Point p;
        p.x = kp[0];
        p.y = kp[1];
        p.z = kp[2];
        s[j].valid = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);  // hidden joints are NaN
        if (s[j].valid) tf2::doTransform(p, p, t);
        s[j].position = Eigen::Vector3d(p.x, p.y, p.z);
      }
      people.push_back(s);
      ids.push_back(o.label_id);  // v3.x: label_id is the tracking id
      confidence.push_back(std::max(0.0, std::min(1.0, o.confidence / 100.0)));
    }
    const int chosen = selector_.select(people, ids);
    if (chosen < 0) return;
    Skeleton::Ptr out(new Skeleton);
    out->header.stamp = msg->header.stamp;
    out->header.frame_id = base_frame_;
    out->track_id = ids[chosen];
    for (int j = 0; j < core::BODY18_COUNT; ++j) {
      const core::Keypoint3& k = people[chosen][j];
      out->keypoints[j].valid = k.valid;
      out->keypoints[j].confidence = static_cast<float>(confidence[chosen]);
      out->keypoints[j].position.x = k.valid ? k.position.x() : std::numeric_limits<double>::quiet_NaN();
      out->keypoints[j].position.y = k.valid ? k.position.y() : std::numeric_limits<double>::quiet_NaN();
      out->keypoints[j].position.z = k.valid ? k.position.z() : std::numeric_limits<double>::quiet_NaN();
    }
    pub_.publish(Skeleton::ConstPtr(out));
  }

  std::string base_frame_, position_frame_;
  core::PersonSelector selector_;
  std::shared_ptr<tf2_ros::Buffer> tf_buffer_;
  std::shared_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::ZedBodyInputNodelet, nodelet::Nodelet)
