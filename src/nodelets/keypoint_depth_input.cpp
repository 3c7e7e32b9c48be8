// Generic keypoint input: 2D BODY_18 keypoints from any detector plus an aligned depth image and CameraInfo,
// synchronised with message_filters (approximate time), deprojected to 3D in the camera's optical frame.
#include <cv_bridge/cv_bridge.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <memory>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <pluginlib/class_list_macros.hpp>

#include "fuzzy_walker/Keypoints2D.h"
#include "fuzzy_walker/Skeleton.h"
#include "fuzzy_walker/core/body/keypoints.h"

namespace fuzzy_walker {

class KeypointDepthInputNodelet : public nodelet::Nodelet {
  using Policy = message_filters::sync_policies::ApproximateTime<Keypoints2D, sensor_msgs::Image, sensor_msgs::CameraInfo>;

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    double skew;
    pnh.param("min_confidence", min_confidence_, 0.3);
    pnh.param("depth_window", depth_half_, 2);
    pnh.param("depth_min_valid", depth_min_valid_, 5);
    pnh.param("max_depth", max_depth_, 8.0);
    pnh.param("max_sync_skew", skew, 0.05);
    if (!(skew > 0) || depth_half_ < 0 || depth_half_ > 5 || depth_min_valid_ < 1 || !(max_depth_ > 0)) {
      NODELET_FATAL("keypoint_depth_input: max_sync_skew > 0 s, depth_window 0-5 px, depth_min_valid >= 1, "
                    "max_depth > 0 m; not starting");
      return;
    }
    pub_ = nh.advertise<Skeleton>("body/skeleton_raw", 5);
    kp_sub_.subscribe(nh, "body/keypoints_2d", 5);
    depth_sub_.subscribe(nh, "camera/depth", 5);
    info_sub_.subscribe(nh, "camera/camera_info", 5);
    sync_.reset(new message_filters::Synchronizer<Policy>(Policy(10), kp_sub_, depth_sub_, info_sub_));
    sync_->setMaxIntervalDuration(ros::Duration(skew));  // inputs further apart than this never pair
    sync_->registerCallback(&KeypointDepthInputNodelet::inputsCb, this);
  }

  void inputsCb(const Keypoints2D::ConstPtr& kp, const sensor_msgs::Image::ConstPtr& depth_msg,
                const sensor_msgs::CameraInfo::ConstPtr& info) {
    const core::Pinhole cam{info->K[0], info->K[4], info->K[2], info->K[5]};
    if (!cam.valid()) {
      NODELET_WARN_THROTTLE(1.0, "keypoint_depth_input: CameraInfo without a valid K; skeleton dropped");
      return;
    }
    cv::Mat depth;  // [m], CV_32F
    try {
      cv_bridge::CvImageConstPtr img = cv_bridge::toCvShare(depth_msg);
      if (depth_msg->encoding == sensor_msgs::image_encodings::TYPE_16UC1) img->image.convertTo(depth, CV_32F, 0.001);
      else if (depth_msg->encoding == sensor_msgs::image_encodings::TYPE_32FC1) depth = img->image;
      else {
        NODELET_WARN_THROTTLE(1.0, "keypoint_depth_input: depth encoding %s is neither 16UC1 (mm) nor 32FC1 (m)",
                              depth_msg->encoding.c_str());
        return;
      }
    } catch (const cv_bridge::Exception& e) {
      NODELET_WARN_THROTTLE(1.0, "keypoint_depth_input: %s", e.what());
      return;
    }
    // the keypoints are pixels of the image CameraInfo describes; a depth image of another size is not aligned
    // to it, and looking its pixels up would place joints at some other point's depth
    if (info->width != 0 && info->height != 0 &&
        (static_cast<uint32_t>(depth.cols) != info->width || static_cast<uint32_t>(depth.rows) != info->height)) {
      NODELET_WARN_THROTTLE(1.0, "keypoint_depth_input: depth image %dx%d is not the %ux%u of camera_info: not aligned "
                            "to the keypoints' image; skeleton dropped", depth.cols, depth.rows, info->width, info->height);
      return;
    }
    // undistorted pixel coordinates (P = K keeps them in pixels) for the deprojection; the depth lookup uses
    // the raw pixel, since the aligned depth image shares the raw image's grid
    std::vector<cv::Point2f> raw(core::BODY18_COUNT), undistorted;
    for (int j = 0; j < core::BODY18_COUNT; ++j) raw[j] = cv::Point2f(kp->keypoints[j].u, kp->keypoints[j].v);
    bool distorted = false;
    for (double d : info->D) distorted = distorted || d != 0.0;
    if (distorted) {
      const cv::Mat K(3, 3, CV_64F, const_cast<double*>(info->K.data()));
      const cv::Mat D(1, static_cast<int>(info->D.size()), CV_64F, const_cast<double*>(info->D.data()));
      cv::undistortPoints(raw, undistorted, K, D, cv::noArray(), K);
    } else {
      undistorted = raw;
    }
    Skeleton::Ptr out(new Skeleton);
    out->header = kp->header;
    out->track_id = kp->track_id;
    for (int j = 0; j < core::BODY18_COUNT; ++j) {
      const Keypoint2D& k = kp->keypoints[j];
      Keypoint3D& o = out->keypoints[j];
      o.confidence = k.confidence;
      const bool detected = std::isfinite(k.u) && std::isfinite(k.v) && k.u >= 0 && k.v >= 0 && k.confidence >= min_confidence_;
      const double z = detected ? core::robustDepth(depth.ptr<float>(0), depth.cols, depth.rows, depth.step1(), k.u, k.v,
                                                    depth_half_, depth_min_valid_, max_depth_)
                                : std::numeric_limits<double>::quiet_NaN();
      if (!std::isfinite(z)) {
        o.position.x = o.position.y = o.position.z = 0.0;  // not found: valid = false says so; no NaN to trip over
        o.valid = false;
        continue;
      }
      const Eigen::Vector3d p = core::deproject(undistorted[j].x, undistorted[j].y, z, cam);
      o.position.x = p.x();
      o.position.y = p.y();
      o.position.z = p.z();
      o.valid = true;
    }
    pub_.publish(Skeleton::ConstPtr(out));
  }

  double min_confidence_{0.3}, max_depth_{8.0};
  int depth_half_{2}, depth_min_valid_{5};
  message_filters::Subscriber<Keypoints2D> kp_sub_;
  message_filters::Subscriber<sensor_msgs::Image> depth_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> info_sub_;
  std::unique_ptr<message_filters::Synchronizer<Policy>> sync_;
  ros::Publisher pub_;
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::KeypointDepthInputNodelet, nodelet::Nodelet)
