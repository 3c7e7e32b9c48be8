// Test-only nodelet: publishes skeletons into the graph and checks that the keypoint stage hands the very same
// message object on (no serialisation, no copy) when producer and consumer share the manager.
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <pluginlib/class_list_macros.hpp>

#include "fuzzy_walker/Skeleton.h"

namespace fuzzy_walker {

class ZeroCopyProbe : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    pub_ = nh.advertise<Skeleton>("body/skeleton_raw", 5);
    result_pub_ = nh.advertise<std_msgs::String>("zero_copy/result", 1, true);
    sub_ = nh.subscribe("body/skeleton", 5, &ZeroCopyProbe::receivedCb, this);
    timer_ = nh.createTimer(ros::Duration(0.1), &ZeroCopyProbe::sendCb, this);
  }

  void sendCb(const ros::TimerEvent&) {
    if (pub_.getNumSubscribers() == 0 || sub_.getNumPublishers() == 0) return;
    Skeleton::Ptr s(new Skeleton);
    s->header.stamp = ros::Time::now();
    s->header.frame_id = "base_link";
    for (int j = 0; j < 18; ++j) {
      s->keypoints[j].position.x = 0.1 * j;
      s->keypoints[j].confidence = 1.0;
      s->keypoints[j].valid = true;
    }
    last_sent_ = s.get();
    ++sent_;
    pub_.publish(Skeleton::ConstPtr(s));
  }

  void receivedCb(const Skeleton::ConstPtr& msg) {
    ++received_;
    if (msg.get() == last_sent_) ++same_;
    std_msgs::String r;
    r.data = "sent " + std::to_string(sent_) + " received " + std::to_string(received_) + " same " + std::to_string(same_);
    result_pub_.publish(r);
  }

  const Skeleton* last_sent_{nullptr};
  int sent_{0}, received_{0}, same_{0};
  ros::Publisher pub_, result_pub_;
  ros::Subscriber sub_;
  ros::Timer timer_;
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::ZeroCopyProbe, nodelet::Nodelet)
