// F/T input: the handle quantities from the raw wrench, one sample at a time (core::HandleModel): the tare, the
// walker frame, the push, the vertical load, the sensor's yaw torque, the working hand's grip torque and the
// contact state. ft/handle goes out for every sample, or at ~handle_rate as the mean of the samples in between
// (core::HandleAverager: anti-aliased, and a fraction of the messages for its four subscribers); ft/wrench only
// while someone subscribes.
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Geometry>
#include <boost/thread/recursive_mutex.hpp>
#include <cmath>
#include <memory>
#include <pluginlib/class_list_macros.hpp>

#include "fuzzy_walker/HandleConfig.h"
#include "fuzzy_walker/HandleInput.h"
#include "fuzzy_walker/core/handle.h"
#include "fuzzy_walker/core/handle_average.h"
#include "fuzzy_walker/core/reconfigure_guard.h"
#include "fuzzy_walker/ros/guard_clock.h"
#include "fuzzy_walker/ros/working_side.h"

namespace fuzzy_walker {

class FtInputNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("base_frame", base_frame_, "base_link");
    pnh.param("tare_samples", tare_samples_, 50);
    std::string force_axis, torque_axis, why;
    pnh.param<std::string>("force_axis", force_axis, "x");
    pnh.param<std::string>("torque_axis", torque_axis, "z");
    pnh.param("force_sign", geometry_.force_sign, 1.0);
    pnh.param("torque_sign", geometry_.torque_sign, 1.0);
    pnh.param("handle_rate", handle_rate_, 0.0);
    // the supervisor's and the controllers' freshness limits are 0.1 s: three output periods must fit in them
    if (!std::isfinite(handle_rate_) || (handle_rate_ != 0.0 && (handle_rate_ < 30.0 || handle_rate_ > 2000.0)) ||
        !gate_.configure(handle_rate_)) {
      NODELET_FATAL("ft_input: handle_rate must be 0 (every sample) or 30-2000 Hz (got %g); not starting (no handle "
                    "input, so the controllers command zero)", handle_rate_);
      return;
    }
    geometry_.force_axis = axisIndex(force_axis);
    geometry_.torque_axis = axisIndex(torque_axis);
    if (!model_.configure(geometry_, &why) || tare_samples_ < 1) {
      NODELET_FATAL("ft_input: force_axis/torque_axis must be x, y or z, signs +1 or -1, tare_samples >= 1 (%s); "
                    "not starting (no handle input, so the controllers command zero)", why.c_str());
      return;
    }
    if (!readWorkingSide(nh, &side_, &why)) {
      NODELET_FATAL("ft_input: %s; not starting (the grip torque needs the working hand's grip)", why.c_str());
      return;
    }
    grip_frame_ = std::string(core::sideName(side_)) + "_grip";
    pnh.param<std::string>("grip_frame", grip_frame_, grip_frame_);
    model_.tare().setSamples(static_cast<std::size_t>(tare_samples_));
    tf_buffer_ = std::make_shared<tf2_ros::Buffer>();
    tf_listener_ = std::make_shared<tf2_ros::TransformListener>(*tf_buffer_);
    wrench_pub_ = nh.advertise<geometry_msgs::WrenchStamped>("ft/wrench", 10);
    handle_pub_ = nh.advertise<HandleInput>("ft/handle", 10);
    tare_srv_ = nh.advertiseService("ft/tare", &FtInputNodelet::tare, this);
    server_ = std::make_shared<dynamic_reconfigure::Server<HandleConfig>>(config_mutex_, pnh);
    server_->setCallback([this](HandleConfig& c, uint32_t) { reconfigure(c); });
    sub_ = nh.subscribe("ft/raw", 50, &FtInputNodelet::wrenchCb, this, ros::TransportHints().tcpNoDelay());
  }

  static int axisIndex(const std::string& a) { return a == "x" ? 0 : a == "y" ? 1 : a == "z" ? 2 : -1; }

  void reconfigure(HandleConfig& c) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    std::string why;
    auto apply = [this](const HandleConfig& x, std::string* w) {
      core::ContactParams p;
      p.load_weight = x.contact_load_weight;
      p.hold_effort = x.contact_hold_effort;
      p.doubt_effort = x.contact_doubt_effort;
      p.drop_rate = x.contact_drop_rate;
      p.rate_window = x.contact_rate_window;
      p.release_time = x.contact_release_time;
      p.hold_time = x.contact_hold_time;
      return model_.contact().configure(p, w);
    };
    if (!guard_.update(c, apply, &why))
      NODELET_ERROR("ft_input: contact parameters refused, the ones in force stay: %s", why.c_str());
  }

  // The sensor's mount and the grip are static (the walker's URDF): looked up once, handle input withheld until
  // both exist.
  bool haveGeometry(const std::string& sensor_frame) {
    if (have_geometry_) return true;
    try {
      const auto to_base = tf_buffer_->lookupTransform(base_frame_, sensor_frame, ros::Time(0));
      const auto grip = tf_buffer_->lookupTransform(sensor_frame, grip_frame_, ros::Time(0));
      geometry_.rotation = Eigen::Quaterniond(to_base.transform.rotation.w, to_base.transform.rotation.x,
                                              to_base.transform.rotation.y, to_base.transform.rotation.z)
                               .normalized()
                               .toRotationMatrix();
      geometry_.grip = Eigen::Vector3d(grip.transform.translation.x, grip.transform.translation.y,
                                       grip.transform.translation.z);
    } catch (const tf2::TransformException& e) {
      NODELET_WARN_THROTTLE(1.0, "ft_input: no transform %s <- %s <- %s yet (%s); handle input withheld",
                            base_frame_.c_str(), sensor_frame.c_str(), grip_frame_.c_str(), e.what());
      return false;
    }
    std::string why;
    if (!model_.configure(geometry_, &why)) {
      NODELET_ERROR_THROTTLE(5.0, "ft_input: the sensor's mount is unusable (%s); handle input withheld", why.c_str());
      return false;
    }
    NODELET_INFO("ft_input: %s grip at (%.3f, %.3f, %.3f) m in %s", core::sideName(side_), geometry_.grip.x(),
                 geometry_.grip.y(), geometry_.grip.z(), sensor_frame.c_str());
    have_geometry_ = true;
    return true;
  }

  void wrenchCb(const geometry_msgs::WrenchStamped::ConstPtr& msg) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    const auto& mf = msg->wrench.force;
    const auto& mt = msg->wrench.torque;
    const bool geometry = haveGeometry(msg->header.frame_id);
    core::Wrench6 tared;
    core::HandleSample h;
    // The contact test measures how fast the effort falls on the samples' own stamps (the sensor's time,
    // core::SampleClock), which stay evenly spaced when records arrive in bursts of a packet; arrival times would
    // not. It is not a watchdog: the freshness checks downstream run on the guard clock.
    const double t = msg->header.stamp.isZero() ? guardNow() : msg->header.stamp.toSec();
    if (!model_.update({mf.x, mf.y, mf.z, mt.x, mt.y, mt.z}, t, &tared, &h)) {
      ++rejected_;
      NODELET_WARN_THROTTLE(1.0, "ft_input: dropped %lu wrench samples with NaN/Inf", rejected_);
      return;
    }
    if (wrench_pub_.getNumSubscribers() > 0) {  // lazy: nobody reads it on the control path
      geometry_msgs::WrenchStamped::Ptr out(new geometry_msgs::WrenchStamped);
      out->header = msg->header;
      out->wrench.force.x = tared[0];
      out->wrench.force.y = tared[1];
      out->wrench.force.z = tared[2];
      out->wrench.torque.x = tared[3];
      out->wrench.torque.y = tared[4];
      out->wrench.torque.z = tared[5];
      wrench_pub_.publish(geometry_msgs::WrenchStamped::ConstPtr(out));
    }
    if (!geometry) return;
    // Decimated: the mean of the samples since the last output, stamped with the newest of them (so a command's
    // stamp still says how old its newest data is); the window is judged on those stamps.
    averager_.add(h);
    if (!gate_.due(t) || !averager_.take(&h)) return;
    HandleInput::Ptr m(new HandleInput);
    m->header = msg->header;
    m->push_force = h.push;
    m->vertical_load = h.vertical_load;
    m->yaw_torque = h.yaw_torque;
    m->grip_torque = h.grip_torque;
    m->contact = static_cast<uint8_t>(h.contact);
    m->effort = h.effort;
    handle_pub_.publish(HandleInput::ConstPtr(m));
  }

  // The bias is the mean of the latest samples, so the call returns at once (it runs on the same queue as the data).
  bool tare(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    std::string why;
    res.success = model_.tare().tare(&why);
    res.message = res.success ? "bias set from " + std::to_string(model_.tare().samples()) + " samples" : why;
    if (res.success) {
      const core::Wrench6& b = model_.tare().bias();
      NODELET_INFO("ft_input: tared (force %.2f %.2f %.2f N, torque %.3f %.3f %.3f N m)", b[0], b[1], b[2], b[3], b[4], b[5]);
    }
    return true;
  }

  std::string base_frame_, grip_frame_;
  int tare_samples_{50};
  double handle_rate_{0.0};  // [Hz] ft/handle output rate, 0: every sample
  core::HandleAverager averager_;
  core::OutputGate gate_;
  core::Side side_{core::Side::Right};
  core::HandleGeometry geometry_;
  core::HandleModel model_;
  bool have_geometry_{false};
  boost::recursive_mutex config_mutex_;
  core::ReconfigureGuard<HandleConfig> guard_{HandleConfig::__getDefault__()};
  std::shared_ptr<dynamic_reconfigure::Server<HandleConfig>> server_;
  std::shared_ptr<tf2_ros::Buffer> tf_buffer_;
  std::shared_ptr<tf2_ros::TransformListener> tf_listener_;
  unsigned long rejected_{0};
  ros::Publisher wrench_pub_, handle_pub_;
  ros::ServiceServer tare_srv_;
  ros::Subscriber sub_;
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::FtInputNodelet, nodelet::Nodelet)
