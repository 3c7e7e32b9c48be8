#include "fuzzy_walker/ros/handle_stage.h"

#include <Eigen/Geometry>
#include <cmath>

#include "fuzzy_walker/HandleInput.h"
#include "fuzzy_walker/ros/conversions.h"
#include "fuzzy_walker/ros/watchdog_clock.h"
#include "fuzzy_walker/ros/working_side.h"

namespace fuzzy_walker {

bool HandleStage::init(ros::NodeHandle& nh, ros::NodeHandle& pnh, std::string* why) {
  pnh.param<std::string>("base_frame", base_frame_, "base_link");
  pnh.param("tare_samples", tare_samples_, 50);
  std::string force_axis, torque_axis;
  pnh.param<std::string>("force_axis", force_axis, "x");
  pnh.param<std::string>("torque_axis", torque_axis, "z");
  pnh.param("force_sign", geometry_.force_sign, 1.0);
  pnh.param("torque_sign", geometry_.torque_sign, 1.0);
  pnh.param("handle_rate", handle_rate_, 0.0);
  // what a tare accepts (core::TareLimits): the defaults suit a sensor tared on its own first (ft/sensor_tare),
  // so the host bias is a residual; a load on the handle, or a hand's tremor, is refused
  pnh.param("tare_max_force_sd", tare_limits_.max_force_sd, 1.0);
  pnh.param("tare_max_torque_sd", tare_limits_.max_torque_sd, 0.1);
  pnh.param("tare_max_force", tare_limits_.max_force, 10.0);
  pnh.param("tare_max_torque", tare_limits_.max_torque, 1.0);
  pnh.param("stream_gap", stream_gap_, 0.5);
  if (!core::validate(tare_limits_).empty() || !std::isfinite(stream_gap_) || !(stream_gap_ > 0.0)) {
    *why = "tare_max_* must be finite and >= 0 (0: no limit), stream_gap > 0 s";
    return false;
  }
  // the supervisor's and the controllers' freshness limits are 0.1 s: three output periods must fit in them
  if (!std::isfinite(handle_rate_) || (handle_rate_ != 0.0 && (handle_rate_ < 30.0 || handle_rate_ > 2000.0)) ||
      !gate_.configure(handle_rate_)) {
    *why = "handle_rate must be 0 (every sample) or 30-2000 Hz (got " + std::to_string(handle_rate_) + ")";
    return false;
  }
  geometry_.force_axis = axisIndex(force_axis);
  geometry_.torque_axis = axisIndex(torque_axis);
  std::string reason;
  if (!model_.configure(geometry_, &reason) || tare_samples_ < 1) {
    *why = "force_axis/torque_axis must be x, y or z, signs +1 or -1, tare_samples >= 1 (" + reason + ")";
    return false;
  }
  if (!readWorkingSide(nh, &side_, &reason)) {
    *why = reason + " (the grip torque needs the working hand's grip)";
    return false;
  }
  grip_frame_ = std::string(core::sideName(side_)) + "_grip";
  pnh.param<std::string>("grip_frame", grip_frame_, grip_frame_);
  model_.tare().setSamples(static_cast<std::size_t>(tare_samples_));
  tf_buffer_ = std::make_shared<tf2_ros::Buffer>();
  tf_listener_ = std::make_shared<tf2_ros::TransformListener>(*tf_buffer_);
  wrench_pub_ = nh.advertise<geometry_msgs::WrenchStamped>("ft/wrench", 10);
  handle_pub_ = nh.advertise<HandleInput>("ft/handle", 10);
  tare_srv_ = nh.advertiseService("ft/tare", &HandleStage::tare, this);
  if (!readCeiling(pnh, why)) return false;
  server_ = std::make_shared<dynamic_reconfigure::Server<HandleConfig>>(mutex_, pnh);
  server_->setCallback([this](HandleConfig& c, uint32_t) { reconfigure(c); });
  return true;
}

namespace {
core::ContactParams contactParams(const HandleConfig& x) {
  core::ContactParams p;
  p.load_weight = x.contact_load_weight;
  p.max_lean = x.contact_max_lean;
  p.hold_effort = x.contact_hold_effort;
  p.doubt_effort = x.contact_doubt_effort;
  p.drop_rate = x.contact_drop_rate;
  p.rate_window = x.contact_rate_window;
  p.release_time = x.contact_release_time;
  p.hold_time = x.contact_hold_time;
  return p;
}
}  // namespace

// The launch ceiling of the contact test (core::checkCeiling): ~ceiling/<cfg key>, read once; a key not given is
// capped at its value at launch.
bool HandleStage::readCeiling(ros::NodeHandle& pnh, std::string* why) {
  HandleConfig launch = HandleConfig::__getDefault__();
  launch.__fromServer__(pnh);
  HandleConfig ceiling = launch;
  ceiling.__fromServer__(ros::NodeHandle(pnh, "ceiling"));
  ceiling_ = contactParams(ceiling);
  const std::string bad = core::validate(ceiling_);
  if (!bad.empty()) {
    *why = "~ceiling is not a usable contact test (" + bad + ")";
    return false;
  }
  return true;
}

int HandleStage::axisIndex(const std::string& a) { return a == "x" ? 0 : a == "y" ? 1 : a == "z" ? 2 : -1; }

void HandleStage::reconfigure(HandleConfig& c) {
  boost::recursive_mutex::scoped_lock lock(mutex_);
  std::string why;
  auto apply = [this](const HandleConfig& x, std::string* w) {
    const core::ContactParams p = contactParams(x);
    *w = core::checkCeiling(p, ceiling_);
    return w->empty() && model_.contact().configure(p, w);
  };
  if (!guard_.update(c, apply, &why)) ROS_ERROR("handle_stage: contact parameters refused, the ones in force stay: %s", why.c_str());
}

// The sensor's mount and the grip are static (the walker's URDF): looked up once, handle input withheld until
// both exist.
bool HandleStage::haveGeometry(const std::string& sensor_frame) {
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
    ROS_WARN_THROTTLE(1.0, "handle_stage: no transform %s <- %s <- %s yet (%s); handle input withheld", base_frame_.c_str(),
                      sensor_frame.c_str(), grip_frame_.c_str(), e.what());
    return false;
  }
  std::string why;
  if (!model_.configure(geometry_, &why)) {
    ROS_ERROR_THROTTLE(5.0, "handle_stage: the sensor's mount is unusable (%s); handle input withheld", why.c_str());
    return false;
  }
  ROS_INFO("handle_stage: %s grip at (%.3f, %.3f, %.3f) m in %s", core::sideName(side_), geometry_.grip.x(),
           geometry_.grip.y(), geometry_.grip.z(), sensor_frame.c_str());
  have_geometry_ = true;
  // nothing more to look up: the listener's thread (a 100 Hz poll) and its /tf subscriptions go
  tf_listener_.reset();
  tf_buffer_.reset();
  return true;
}

double HandleStage::nextDue() {
  boost::recursive_mutex::scoped_lock lock(mutex_);  // reconfigure may change the rate
  return gate_.nextDue();
}

void HandleStage::streamRestarted(const std::string& why) {
  boost::recursive_mutex::scoped_lock lock(mutex_);
  if (tared_) ROS_WARN("handle_stage: the F/T stream restarted (%s): the host tare is void; tare again (ft/tare)", why.c_str());
  tared_ = false;
  model_.tare().setSamples(static_cast<std::size_t>(tare_samples_));  // a tare averages this stream's samples only
}

bool HandleStage::process(const core::Wrench6& raw, const ros::Time& stamp, const std::string& frame) {
  boost::recursive_mutex::scoped_lock lock(mutex_);
  // a gap this long is a new stream (a sensor that came back may carry another bias); on the watchdog clock, so a
  // stalled simulation is no gap
  const double arrival = watchdogNow();
  if (last_arrival_ >= 0.0 && (arrival - last_arrival_ > stream_gap_ || arrival < last_arrival_))
    streamRestarted("no sample for " + std::to_string(arrival - last_arrival_) + " s");
  last_arrival_ = arrival;
  const bool geometry = haveGeometry(frame);
  core::Wrench6 tared;
  core::HandleSample h;
  // The contact test measures how fast the effort falls on the samples' own stamps (the sensor's time,
  // core::SampleClock), which stay evenly spaced when records arrive in bursts of a packet; arrival times would
  // not. It is not a watchdog: the freshness checks downstream run on the watchdog clock.
  const double t = stamp.isZero() ? watchdogNow() : stamp.toSec();
  if (!model_.update(raw, t, &tared, &h)) {
    ++rejected_;
    ROS_WARN_THROTTLE(1.0, "handle_stage: dropped %lu wrench samples with NaN/Inf", rejected_);
    return false;
  }
  if (wrench_pub_.getNumSubscribers() > 0) wrench_pub_.publish(wrenchMsg(tared, stamp, frame));  // lazy: not on the control path
  if (!geometry) return false;
  // Decimated: the mean of the samples since the last output, stamped with the newest of them (so a command's
  // stamp still says how old its newest data is); the window is judged on those stamps.
  averager_.add(h);
  if (!gate_.due(t) || !averager_.take(&h)) return false;
  HandleInput::Ptr m(new HandleInput);
  m->header.stamp = stamp;
  m->header.frame_id = frame;
  m->push_force = h.push;
  m->vertical_load = h.vertical_load;
  m->yaw_torque = h.yaw_torque;
  m->grip_torque = h.grip_torque;
  m->contact = static_cast<uint8_t>(h.contact);
  m->effort = h.effort;
  m->tared = tared_;
  m->side = core::sideName(side_);
  handle_pub_.publish(HandleInput::ConstPtr(m));
  return true;
}

// The bias is the mean of the latest samples, so the call returns at once. A tare with a load on the handle or a
// moving one is refused (core::TareLimits) and the previous state stays.
bool HandleStage::tare(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  boost::recursive_mutex::scoped_lock lock(mutex_);
  std::string why;
  res.success = model_.tare().tare(&why, tare_limits_);
  res.message = res.success ? "bias set from " + std::to_string(model_.tare().samples()) + " samples"
                            : "tare refused: " + why + " (nobody may touch the handle)";
  if (res.success) tared_ = true;
  else ROS_WARN("handle_stage: %s", res.message.c_str());
  if (res.success) {
    const core::Wrench6& b = model_.tare().bias();
    ROS_INFO("handle_stage: tared (force %.2f %.2f %.2f N, torque %.3f %.3f %.3f N m)", b[0], b[1], b[2], b[3], b[4], b[5]);
  }
  return true;
}

}  // namespace fuzzy_walker
