// A simulated Ranger Mini V3 on an in-process CAN wire (~interface inproc, in ranger_base's manager) or on a wire
// between processes (~interface unix, in a process of its own: the benchmark runs it niced, apart from the
// stack's CPU figure): it answers the real protocol (0x421, 0x141, 0x111) within
// a 5 ms physics step (on ROS time, the simulated clock in a trial) and streams the real feedback (0x211, 0x221,
// 0x291, 0x361) at 50 Hz of physical time, as the real base does: a simulated clock that stalls stalls the
// physics, not the CAN feedback, with Double-Ackermann kinematics, the base's
// own 500 ms command timeout and acceleration limits. Faults can be injected on sim/base_fault.
// AgileX publishes neither the Ranger Mini V3's acceleration nor its braking: the defaults (speeding up at
// 1 m/s^2, braking at 4 m/s^2, wheels steering at 2 rad/s) are assumptions of this simulator, parameters so a
// lab can set what it measures on its base (doc/simulation.md).
#include <geometry_msgs/Pose2D.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>

#include "fuzzy_walker/CanFrame.h"
#include "fuzzy_walker/core/base/ackermann.h"
#include "fuzzy_walker/core/base/ranger_protocol.h"
#include "fuzzy_walker/io/can_bus.h"
#include "fuzzy_walker/ros/watchdog_clock.h"

namespace fuzzy_walker {

class SimRangerBaseNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string transport, wire, unix_wire;
    pnh.param<std::string>("interface", transport, "inproc");
    pnh.param<std::string>("inproc_wire", wire, "ranger");
    pnh.param<std::string>("unix_wire", unix_wire, "ranger");
    pnh.param("max_accel", max_accel_, 1.0);
    pnh.param("max_decel", max_decel_, 4.0);
    pnh.param("max_steer_rate", max_steer_rate_, 2.0);
    pnh.param("pose_rate", pose_rate_, 50.0);  // [Hz] sim/base_pose, the true pose (at most the 200 Hz physics)
    pnh.param("listen_first", listen_first_, 1.0);  // [s, watchdog clock] silent at start, hearing base/interface
    if (!(max_accel_ > 0.0) || !(max_decel_ > 0.0) || !(max_steer_rate_ > 0.0) || !(pose_rate_ > 0.0) ||
        !(listen_first_ >= 0.0 && listen_first_ <= 5.0) ||
        (transport != "inproc" && transport != "unix")) {
      NODELET_FATAL("sim_ranger_base: max_accel, max_decel, max_steer_rate and pose_rate must be > 0, listen_first "
                    "0-5 s, interface inproc|unix; not starting");
      return;
    }
    if (transport == "unix") bus_.reset(new io::UnixWireBus(unix_wire, io::UnixWireBus::End::Base));
    else bus_ = io::InProcessWire::named(wire)->endpoint();
    std::string error;
    if (!bus_->open(&error)) {
      // a second simulated base on the same wire: refuse rather than answer the host twice
      NODELET_FATAL("sim_ranger_base: %s; not starting", error.c_str());
      bus_.reset();
      return;
    }
    // A synthetic source like the others (synthetic_guard.py): it announces itself, so a real base on this master
    // refuses to move, and it stops answering if base/interface says a real base (SocketCAN) is here.
    synthetic_pub_ = nh.advertise<std_msgs::String>("sim/synthetic_source", 1, true);
    std_msgs::String::Ptr me(new std_msgs::String);
    me->data = getName();
    synthetic_pub_.publish(std_msgs::String::ConstPtr(me));
    interface_sub_ = nh.subscribe<std_msgs::String>("base/interface", 1, [this](const std_msgs::String::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      interface_heard_ = true;
      if (m->data.rfind("socketcan", 0) != 0) return;
      if (!refused_) NODELET_FATAL("sim_ranger_base: a real base (%s) is on this ROS master: the simulated base stops "
                                   "answering", m->data.c_str());
      refused_ = true;
    });
    pose_pub_ = nh.advertise<geometry_msgs::Pose2D>("sim/base_pose", 10);
    rx_pub_ = nh.advertise<CanFrame>("sim/base_rx", 50);  // every frame the host sent, for tests
    fault_sub_ = nh.subscribe("sim/base_fault", 5, &SimRangerBaseNodelet::faultCb, this);
    // The watchdog clock: ROS time under use_sim_time, so a trial runs the base at the simulated clock like every
    // other node; monotonic otherwise, like a real base's own clock. A wall-clock timer here stalled for seconds
    // when the wall clock was set back (clock_step.test: roscpp's wall timer thread waited out the step), so the
    // simulated base stopped moving and reporting frames while the stack under test was fine.
    timer_.start(nh, kStep, [this](double /*lateness*/) { tick(); });
    feedback_timer_ = nh.createSteadyTimer(ros::WallDuration(kPeriod), [this](const ros::SteadyTimerEvent&) { feedback(); });
  }

  // "standby": a reboot (standby, 0x421 ignored for 0.5 s); "rc": the remote takes over until "none";
  // "estop": the base's e-stop until "none".
  void faultCb(const std_msgs::String::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    fault_ = m->data;
    NODELET_INFO("sim_ranger_base: fault \"%s\"", fault_.c_str());
    if (fault_ == "standby") {
      control_mode_ = core::ranger::CONTROL_STANDBY;
      rebooting_until_ = watchdogNow() + 0.5;
    } else if (fault_ == "rc") {
      control_mode_ = core::ranger::CONTROL_RC;
    } else if (fault_ == "none" && control_mode_ == core::ranger::CONTROL_RC) {
      control_mode_ = core::ranger::CONTROL_STANDBY;
    }
  }

  // Nothing is answered or published until the base/interface of a base on this master could have been heard:
  // listen_first after the first step, and while a connected publisher's latched message has not arrived yet.
  // Otherwise a simulated base beside a real one answered for the ~100 ms the subscription took to connect.
  // Once over, it stays over (a real base that appears later is refused by the subscription's callback), so the
  // 200 Hz step asks the subscriber nothing after the start.
  bool listening(double now) {
    if (listened_) return false;
    if (listen_until_ < 0.0) listen_until_ = now + listen_first_;
    if (!interface_heard_ && (now < listen_until_ || interface_sub_.getNumPublishers() > 0)) return true;
    listened_ = true;
    return false;
  }

  void tick() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (refused_) return;
    const double now = watchdogNow();
    if (listening(now)) return;
    // integrate over the time that really passed: a simulated clock may deliver two steps in one tick, or (its
    // clock advancing 10 ms at a time) two ticks at one instant, the second of which must not move the base
    double dt = now - last_tick_;
    if (last_tick_ < 0.0 || dt > 0.1) dt = kStep;
    if (!(dt > 0.0)) dt = 0.0;
    last_tick_ = now;
    io::CanFrame f;
    while (bus_->receive(&f, 0) == io::CanRead::Frame) {
      if (rx_pub_.getNumSubscribers() > 0) {
        CanFrame::Ptr m(new CanFrame);
        m->header.stamp = ros::Time::now();
        m->id = f.id;
        m->dlc = f.dlc;
        for (int i = 0; i < 8; ++i) m->data[i] = f.data[i];
        rx_pub_.publish(CanFrame::ConstPtr(m));
      }
      if (f.id == core::ranger::kControlModeCommand && fault_ != "rc" && now >= rebooting_until_) {
        control_mode_ = f.data[0] == 1 ? core::ranger::CONTROL_CAN : core::ranger::CONTROL_STANDBY;
      } else if (f.id == core::ranger::kMotionModeCommand && control_mode_ == core::ranger::CONTROL_CAN) {
        if (f.data[0] != mode_) mode_change_until_ = now + 0.3;
        mode_ = f.data[0];
      } else if (f.id == core::ranger::kMotionCommand && f.dlc == 8 && control_mode_ == core::ranger::CONTROL_CAN) {
        target_v_ = 0.001 * static_cast<int16_t>(f.data[0] << 8 | f.data[1]);
        target_w_ = 0.001 * static_cast<int16_t>(f.data[2] << 8 | f.data[3]);
        target_steer_ = 0.001 * static_cast<int16_t>(f.data[6] << 8 | f.data[7]);
        last_cmd_ = now;
      }
    }
    // the base's own watchdog, and no motion outside CAN mode or while the wheels re-orient
    if (now - last_cmd_ > 0.5 || control_mode_ != core::ranger::CONTROL_CAN || now < mode_change_until_ ||
        fault_ == "estop")
      target_v_ = target_w_ = target_steer_ = 0.0;
    const bool braking = std::fabs(target_v_) < std::fabs(v_) || target_v_ * v_ < 0.0;
    const double rate = braking ? max_decel_ : max_accel_;
    const double dv = std::max(-rate * dt, std::min(rate * dt, target_v_ - v_));
    v_ += dv;
    steer_ += std::max(-max_steer_rate_ * dt, std::min(max_steer_rate_ * dt, target_steer_ - steer_));
    odom_.update(motion(), mode_, dt, geometry_);
    // on average at pose_rate and kPeriod however the physics steps fall (the remainder carries over)
    since_pose_ += dt;
    if (since_pose_ + 1e-9 >= 1.0 / pose_rate_) {
      since_pose_ = std::min(since_pose_ - 1.0 / pose_rate_, 1.0 / pose_rate_);
      geometry_msgs::Pose2D p;
      p.x = odom_.x;
      p.y = odom_.y;
      p.theta = odom_.yaw;
      pose_pub_.publish(p);
    }
  }

  core::MotionState motion() const {
    core::MotionState ms;
    ms.linear = v_;
    ms.steering = steer_;
    ms.angular = mode_ == core::ranger::MODE_SPIN ? target_w_ : core::ackermannYawRate(v_, steer_, geometry_);
    return ms;
  }

  void feedback() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (refused_) return;
    const double now = watchdogNow();
    if (listening(now)) return;
    const core::MotionState ms = motion();
    const uint8_t vehicle = fault_ == "estop" ? core::ranger::VEHICLE_ESTOP : core::ranger::VEHICLE_NORMAL;
    send({core::ranger::kSystemState, vehicle, control_mode_, 0x00, 0xF0, 0x00, 0x00, 0x00, count_++});
    auto be16 = [](double x) { const int16_t v = static_cast<int16_t>(std::lround(x * 1000)); return std::make_pair(uint8_t(uint16_t(v) >> 8), uint8_t(v & 0xff)); };
    const auto l = be16(ms.linear), a = be16(ms.angular), s = be16(ms.steering);
    send({core::ranger::kMotionState, l.first, l.second, a.first, a.second, 0, 0, s.first, s.second});
    io::CanFrame mode;
    mode.id = core::ranger::kMotionModeState;
    mode.dlc = 2;
    mode.data[0] = mode_;
    mode.data[1] = now < mode_change_until_ ? 1 : 0;
    bus_->send(mode);
    send({core::ranger::kBms, 87, 100, 0x00, 0xFC, 0xFF, 0xF1, 0x01, 0x31});
  }

  void send(std::initializer_list<uint32_t> idAndBytes) {
    io::CanFrame f;
    auto it = idAndBytes.begin();
    f.id = *it++;
    f.dlc = 8;
    for (int i = 0; i < 8 && it != idAndBytes.end(); ++i, ++it) f.data[i] = static_cast<uint8_t>(*it);
    bus_->send(f);
  }

  std::unique_ptr<io::CanBus> bus_;
  core::AckermannGeometry geometry_;
  core::Odometry2D odom_;
  uint8_t control_mode_{core::ranger::CONTROL_STANDBY}, mode_{core::ranger::MODE_DUAL_ACKERMANN}, count_{0};
  double target_v_{0}, target_w_{0}, target_steer_{0}, v_{0}, steer_{0};
  double last_cmd_{-1e9}, mode_change_until_{0}, rebooting_until_{0}, max_accel_{1.0}, max_decel_{4.0};
  double max_steer_rate_{2.0};
  std::string fault_;
  ros::Publisher pose_pub_, rx_pub_, synthetic_pub_;
  ros::Subscriber fault_sub_, interface_sub_;
  bool refused_{false};  // a real base is on this master
  bool interface_heard_{false};  // a base/interface message arrived
  bool listened_{false};  // the listening at start is over
  double listen_first_{1.0}, listen_until_{-1.0};  // [s] watchdog clock; see listening()
  WatchdogTimer timer_;
  ros::SteadyTimer feedback_timer_;
  double last_tick_{-1.0};  // [s] watchdog clock of the previous physics step
  double since_pose_{0.0}, pose_rate_{50.0};
  std::mutex mutex_;  // the physics (guard timer), the feedback (steady timer) and the fault callback
  static constexpr double kStep = 0.005;   // [s] physics and command handling
  static constexpr double kPeriod = 0.02;  // [s] the base's 50 Hz feedback period
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::SimRangerBaseNodelet, nodelet::Nodelet)
