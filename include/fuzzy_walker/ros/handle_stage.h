#pragma once
// The handle quantities from the raw wrench (core::HandleModel: tare, walker frame, push, vertical load, yaw and
// grip torque, contact), wired to ROS once for the two places they run:
// - the HandleStage nodelet, on ft/raw from any F/T source;
// - the FtDriver's receive thread (~handle_stage true), where the Axia80's records go in straight from the
//   socket, without a 1 kHz hop through a callback queue.
// Either way the stage is named handle_stage: its parameters, its dynamic_reconfigure server (HandleConfig) and
// ft/tare live under <ns>/handle_stage, so profiles, tools and rqt_reconfigure find it in one place.
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/WrenchStamped.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <boost/thread/recursive_mutex.hpp>
#include <memory>
#include <string>

#include "fuzzy_walker/HandleConfig.h"
#include "fuzzy_walker/core/body/abduction.h"  // core::Side
#include "fuzzy_walker/core/ft/handle.h"
#include "fuzzy_walker/core/ft/handle_average.h"
#include "fuzzy_walker/core/reconfigure_guard.h"

namespace fuzzy_walker {

class HandleStage {
 public:
  /// nh: the graph's namespace (ft/handle, ft/wrench, ft/tare); pnh: the stage's own (<ns>/handle_stage). False, with
  /// the reason, on an absurd parameter or a missing working side: the caller does not start, so no handle input
  /// exists and the controllers command zero.
  bool init(ros::NodeHandle& nh, ros::NodeHandle& pnh, std::string* why);
  /// One sample of the raw wrench in the sensor frame `frame`, stamped on the sensor's sample clock. Publishes
  /// ft/wrench (while someone subscribes) and ft/handle (every sample, or at ~handle_rate). Safe to call from
  /// any one thread while reconfigure and ft/tare run on the callback queue. True when this sample closed an
  /// ft/handle message (its stamp is the message's).
  bool process(const core::Wrench6& raw, const ros::Time& stamp, const std::string& frame);
  /// The sample stamp [s] at or after which the next ft/handle message is due (core::OutputGate::nextDue); NaN at
  /// handle_rate 0 and before the first sample.
  double nextDue();
  /// The F/T stream (re)started (a new RDT stream, a power-cycled sensor): the host tare is void until ft/tare is
  /// called again, and ft/handle says so (tared false), which disarms the walker. The stage also finds a restart
  /// by itself: a gap between samples longer than ~stream_gap.
  void streamRestarted(const std::string& why);

 private:
  static int axisIndex(const std::string& a);
  void reconfigure(HandleConfig& c);
  bool readCeiling(ros::NodeHandle& pnh, std::string* why);
  bool haveGeometry(const std::string& sensor_frame);
  bool tare(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);

  std::string base_frame_, grip_frame_;
  int tare_samples_{50};
  double handle_rate_{0.0};  // [Hz] ft/handle output rate, 0: every sample
  core::HandleAverager averager_;
  core::OutputGate gate_;
  core::Side side_{core::Side::Right};
  core::HandleGeometry geometry_;
  core::HandleModel model_;
  bool have_geometry_{false};
  core::TareLimits tare_limits_;
  bool tared_{false};        // a host tare holds for this stream
  double stream_gap_{0.5};   // [s, watchdog clock] a gap between samples this long is a new stream
  double last_arrival_{-1.0};
  core::ContactParams ceiling_;
  boost::recursive_mutex mutex_;
  core::ReconfigureGuard<HandleConfig> guard_{HandleConfig::__getDefault__()};
  std::shared_ptr<dynamic_reconfigure::Server<HandleConfig>> server_;
  std::shared_ptr<tf2_ros::Buffer> tf_buffer_;
  std::shared_ptr<tf2_ros::TransformListener> tf_listener_;
  unsigned long rejected_{0};
  ros::Publisher wrench_pub_, handle_pub_;
  ros::ServiceServer tare_srv_;
};

}  // namespace fuzzy_walker
