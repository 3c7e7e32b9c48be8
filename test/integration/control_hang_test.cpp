// The guard behind the shared control thread (doc/safety.md): RangerBase's commands come in on fw_control, shared
// with the controllers and the supervisor, but its send tick and command timeout run on a thread of their own.
// Here fw_control is made to hang while commands keep coming: none of them reaches the driver, and the base must
// stop on its own 100 ms command timeout, with its 0x111 stream (and odometry) going on; when the thread comes
// back, so do the commands. RangerBase and the simulated base share this test's nodelet loader and its process's
// fw_control, as they would share the walker's manager.
#include <geometry_msgs/TwistStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/loader.h>
#include <ros/ros.h>

#include <atomic>
#include <boost/make_shared.hpp>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

#include "fuzzy_walker/ros/callback_thread.h"

namespace {

struct Hang : ros::CallbackInterface {
  explicit Hang(std::atomic<bool>* release, std::atomic<bool>* hung) : release_(release), hung_(hung) {}
  CallResult call() override {
    *hung_ = true;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);  // never for good
    while (!*release_ && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    *hung_ = false;
    return Success;
  }
  std::atomic<bool>* release_;
  std::atomic<bool>* hung_;
};

class Odom {
 public:
  explicit Odom(ros::NodeHandle& nh) : sub_(nh.subscribe("base/odom", 50, &Odom::cb, this)) {}
  // waits up to `seconds` for a message with `pred(v)`; the time it took [s], or a negative value
  template <class Pred>
  double waitFor(Pred pred, double seconds) {
    const ros::WallTime t0 = ros::WallTime::now();
    const int seen = count();
    while ((ros::WallTime::now() - t0).toSec() < seconds && ros::ok()) {
      {
        std::lock_guard<std::mutex> lock(m_);
        if (n_ > seen && pred(v_)) return (ros::WallTime::now() - t0).toSec();
      }
      ros::WallDuration(0.002).sleep();
    }
    return -1.0;
  }
  int count() {
    std::lock_guard<std::mutex> lock(m_);
    return n_;
  }

 private:
  void cb(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(m_);
    v_ = m->twist.twist.linear.x;
    ++n_;
  }
  std::mutex m_;
  double v_{0.0};
  int n_{0};
  ros::Subscriber sub_;
};

TEST(ControlHang, TheBaseStopsOnItsOwnTimeoutWhileTheControlThreadHangs) {
  ros::NodeHandle nh;
  ros::param::set("/ranger_base/interface", "inproc");
  ros::param::set("/ranger_base/inproc_wire", "control_hang");
  ros::param::set("/sim_base/inproc_wire", "control_hang");
  nodelet::Loader loader;
  const nodelet::M_string remappings;
  const nodelet::V_string argv;
  ASSERT_TRUE(loader.load("/ranger_base", "fuzzy_walker/RangerBase", remappings, argv));
  ASSERT_TRUE(loader.load("/sim_base", "fuzzy_walker/SimRangerBase", remappings, argv));
  // the same thread RangerBase's command subscription is on (its ~control_thread default)
  std::shared_ptr<fuzzy_walker::CallbackThread> control = fuzzy_walker::CallbackThread::shared(fuzzy_walker::kSharedControlThread);

  ros::Publisher cmd = nh.advertise<geometry_msgs::TwistStamped>("base/cmd", 5);
  std::atomic<bool> sending{true};
  std::thread sender([&] {  // 50 Hz, as the supervisor sends, throughout the test
    while (sending && ros::ok()) {
      geometry_msgs::TwistStamped::Ptr m(new geometry_msgs::TwistStamped);
      m->header.stamp = ros::Time::now();
      m->twist.linear.x = 0.3;
      cmd.publish(geometry_msgs::TwistStamped::ConstPtr(m));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  Odom odom(nh);
  const auto moving = [](double v) { return std::abs(v - 0.3) < 0.01; };
  const auto still = [](double v) { return std::abs(v) < 1e-3; };
  EXPECT_GE(odom.waitFor(moving, 20.0), 0.0) << "the base never reached 0.3 m/s";

  std::atomic<bool> release{false}, hung{false};
  control->queue()->addCallback(boost::make_shared<Hang>(&release, &hung), 0);
  const ros::WallTime t0 = ros::WallTime::now();
  while (!hung && (ros::WallTime::now() - t0).toSec() < 5.0) ros::WallDuration(0.001).sleep();
  ASSERT_TRUE(hung) << "fw_control never ran the hang";
  // 100 ms without a command, then 0.3 m/s at the simulated base's deceleration: as in ranger_base_inproc.test's
  // silent command source, well inside the base's own 500 ms
  const double stop = odom.waitFor(still, 2.0);
  EXPECT_GE(stop, 0.0) << "the base kept going while fw_control hung (commands published all along)";
  EXPECT_LT(stop, 0.55);
  const int before = odom.count();
  ros::WallDuration(0.5).sleep();
  EXPECT_GT(odom.count() - before, 15) << "the send tick (and its odometry) stopped with fw_control";
  EXPECT_TRUE(hung) << "the hang ended early: the stop above proves nothing";

  release = true;
  EXPECT_GE(odom.waitFor(moving, 10.0), 0.0) << "the commands did not come back with fw_control";
  sending = false;
  sender.join();
  loader.clear();
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "control_hang_test");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
