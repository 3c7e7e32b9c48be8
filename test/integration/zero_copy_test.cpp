// Zero-copy hand-over through the keypoint stage: a probe and SkeletonFilter share one nodelet loader (as they
// would share the walker's manager), and every skeleton that comes back must be the very object the probe
// published. The probe lives in this test binary, created through the loader's factory, so the installed
// package exports no test-only plugin.
#include <gtest/gtest.h>
#include <nodelet/loader.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_loader.hpp>
#include <ros/ros.h>

#include <atomic>
#include <memory>

#include "fuzzy_walker/Skeleton.h"

namespace {

class ZeroCopyProbe : public nodelet::Nodelet {
 public:
  std::atomic<int> sent{0}, received{0}, same{0};

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    pub_ = nh.advertise<fuzzy_walker::Skeleton>("body/skeleton_raw", 5);
    sub_ = nh.subscribe("body/skeleton", 5, &ZeroCopyProbe::receivedCb, this);
    timer_ = nh.createTimer(ros::Duration(0.05), &ZeroCopyProbe::sendCb, this);
  }

  void sendCb(const ros::TimerEvent&) {
    if (pub_.getNumSubscribers() == 0 || sub_.getNumPublishers() == 0) return;
    fuzzy_walker::Skeleton::Ptr s(new fuzzy_walker::Skeleton);
    s->header.stamp = ros::Time::now();
    s->header.frame_id = "base_link";  // already the walker frame and consistent: the stage forwards it as is
    for (int j = 0; j < 18; ++j) {
      s->keypoints[j].position.x = 0.1 * j;
      s->keypoints[j].confidence = 1.0;
      s->keypoints[j].valid = true;
    }
    last_sent_ = s.get();
    ++sent;
    pub_.publish(fuzzy_walker::Skeleton::ConstPtr(s));
  }

  void receivedCb(const fuzzy_walker::Skeleton::ConstPtr& msg) {
    ++received;
    if (msg.get() == last_sent_) ++same;
  }

  const fuzzy_walker::Skeleton* last_sent_{nullptr};
  ros::Publisher pub_;
  ros::Subscriber sub_;
  ros::Timer timer_;
};

TEST(ZeroCopy, keypointStageForwardsTheSameObject) {
  pluginlib::ClassLoader<nodelet::Nodelet> plugins("nodelet", "nodelet::Nodelet");
  boost::shared_ptr<ZeroCopyProbe> probe(new ZeroCopyProbe);
  nodelet::Loader loader([&](const std::string& type) -> boost::shared_ptr<nodelet::Nodelet> {
    if (type == "test/ZeroCopyProbe") return probe;
    return plugins.createInstance(type);
  });
  const nodelet::M_string remappings;
  const nodelet::V_string argv;
  ASSERT_TRUE(loader.load("/skeleton_filter", "fuzzy_walker/SkeletonFilter", remappings, argv));
  ASSERT_TRUE(loader.load("/zero_copy_probe", "test/ZeroCopyProbe", remappings, argv));
  // the loader owns the probe from here: its timer must go before the loader's callback queues do
  ZeroCopyProbe* const p = probe.get();
  probe.reset();
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (p->received < 10 && ros::WallTime::now() < deadline && ros::ok()) ros::WallDuration(0.05).sleep();
  const int received = p->received, same = p->same;
  EXPECT_GE(received, 10) << "fewer than 10 skeletons came back";
  EXPECT_EQ(same, received) << "a skeleton came back as a copy";
  loader.clear();
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "zero_copy_test");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
