// CAN base output for the AgileX Ranger Mini V3: streams 0x111 at a fixed rate from the latest command of its
// commander (zero when it is stale), asks for CAN mode at power-up and after a reboot (not after a remote
// take-over: base/enable_can_mode), and turns feedback into odometry, battery, diagnostics and a healthy signal.
// The link is SocketCAN (can0 on the walker), an in-process wire (simulator, tests) or a wire to a simulated base
// in another process (benchmark). The base contract it keeps: doc/base.md.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/BatteryState.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <pluginlib/class_list_macros.hpp>
#include <thread>

#include <fuzzy_walker/CommandTiming.h>

#include <mutex>

#include "fuzzy_walker/core/base/ackermann.h"
#include "fuzzy_walker/io/can_bus.h"
#include "fuzzy_walker/io/ranger_driver.h"
#include "fuzzy_walker/io/realtime.h"
#include "fuzzy_walker/core/base/send_phase.h"
#include "fuzzy_walker/core/step_scheduler.h"
#include "fuzzy_walker/ros/base_interlock.h"
#include "fuzzy_walker/ros/callback_thread.h"
#include "fuzzy_walker/ros/watchdog_clock.h"

namespace fuzzy_walker {

class RangerBaseNodelet : public nodelet::Nodelet {
 public:
  ~RangerBaseNodelet() override {
    cmd_sub_.shutdown();
    timer_.stop();  // no send tick after the stop frame below
    running_ = false;
    if (rx_.joinable()) rx_.join();
    if (driver_ && bus_ && bus_->isOpen()) {  // leave the base with an explicit stop, not a stale command
      io::CanFrame stop;
      core::encodeMotionCommand(core::MotionCommand(), &stop);
      bus_->send(stop);
    }
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string transport, device, wire, unix_wire, spot, spin;
    int enable_dlc = 8;
    pnh.param<std::string>("interface", transport, "socketcan");
    pnh.param<std::string>("can_device", device, "can0");
    pnh.param<std::string>("inproc_wire", wire, "ranger");
    pnh.param<std::string>("unix_wire", unix_wire, "ranger");
    pnh.param<std::string>("spot_turn", spot, "hold");
    pnh.param<std::string>("spin_bytes", spin, "angular");
    pnh.param("enable_dlc", enable_dlc, 8);
    pnh.param("cmd_timeout", cfg_.cmd_timeout, 0.1);
    pnh.param("feedback_timeout", cfg_.feedback_timeout, 0.2);
    pnh.param("require_mode_feedback", cfg_.require_mode_feedback, true);
    pnh.param("rate", rate_, 50.0);
    pnh.param("reconnect_period", reconnect_period_, 1.0);
    // On by default: the command is a steady few milliseconds old at its frame instead of 0-20 ms at random
    // (core::SendPhase). The delay adapts to how late the commands come on this computer, from send_delay up to
    // send_delay_max (under half a period, so a frame is never mistaken for the next command's).
    pnh.param("phase_lock", phase_lock_, true);
    pnh.param("send_delay", send_delay_, 0.002);
    pnh.param("send_delay_max", send_delay_max_, 0.45 / rate_);
    pnh.param("publish_tf", publish_tf_, false);
    pnh.param("realtime_priority", realtime_priority_, 0);  // SCHED_FIFO of the receive thread; 0: normal
    pnh.param<std::string>("odom_frame", odom_frame_, "odom");
    pnh.param<std::string>("base_frame", base_frame_, "base_link");
    const bool ok = (transport == "socketcan" || transport == "inproc" || transport == "unix") && (spot == "hold" || spot == "spin") &&
                    (spin == "angular" || spin == "lateral") && (enable_dlc == 1 || enable_dlc == 8) &&
                    cfg_.cmd_timeout > 0.0 && cfg_.cmd_timeout <= 0.5 && cfg_.feedback_timeout > 0.0 && rate_ >= 20.0 &&
                    rate_ <= 200.0 && reconnect_period_ > 0.0 &&
                    send_delay_ >= 0.0 && send_delay_max_ >= send_delay_ && send_delay_max_ < 0.5 / rate_;
    if (!ok) {
      NODELET_FATAL("ranger_base: bad parameters (interface socketcan|inproc|unix, spot_turn hold|spin, spin_bytes "
                    "angular|lateral, enable_dlc 1|8, 0 < cmd_timeout <= 0.5 s, rate 20-200 Hz, 0 <= send_delay <= "
                    "send_delay_max < half a period); not starting: no 0x111 is sent, and the base stops on its "
                    "own command timeout (measure it: base_timeout_check)");
      return;
    }
    // The real base runs on real clocks: under a simulated clock (a bag played with --clock, a shared roscore
    // after a simulation) the odometry and the diagnostics would follow a clock that can stand still.
    if (transport == "socketcan" && ros::Time::isSimTime()) {
      NODELET_FATAL("ranger_base: /use_sim_time is true, but %s is a real base: refusing to start (walker.launch sets "
                    "/use_sim_time false; on a shared master, set it false and restart)", device.c_str());
      return;
    }
    cfg_.spot_turn = spot == "spin" ? core::SpotTurnPolicy::Spin : core::SpotTurnPolicy::Hold;
    cfg_.spin_bytes = spin == "lateral" ? core::SpinBytes::LateralField : core::SpinBytes::AngularField;
    cfg_.enable_dlc = static_cast<uint8_t>(enable_dlc);
    // base/interface and the diagnostics name the link; only "socketcan:..." is a real base to the synthetic
    // sources' guard (synthetic_guard.py, sim_ft_sensor)
    if (transport == "socketcan") {
      bus_.reset(new io::SocketCanBus(device));
      link_name_ = "socketcan:" + device;
    } else if (transport == "unix") {
      bus_.reset(new io::UnixWireBus(unix_wire, io::UnixWireBus::End::Host, 0x200, 0x600));
      link_name_ = "unix:" + unix_wire;
    } else {
      bus_ = io::InProcessWire::named(wire)->endpoint();
      link_name_ = "inproc:" + wire;
    }
    driver_.reset(new io::RangerDriver(*bus_, cfg_));

    odom_pub_ = nh.advertise<nav_msgs::Odometry>("base/odom", 10);
    battery_pub_ = nh.advertise<sensor_msgs::BatteryState>("base/battery", 2);
    healthy_pub_ = nh.advertise<std_msgs::Bool>("base/healthy", 2, true);
    pnh.param("publish_timing", publish_timing_, false);
    if (publish_timing_) timing_pub_ = nh.advertise<CommandTiming>("base/command_timing", 50);
    updater_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    updater_->setHardwareID("ranger_mini_v3@" + link_name_);
    updater_->add("base", this, &RangerBaseNodelet::diagnose);
    // Who may drive it (ros/base_interlock.h): base/interface names the link, a real base refuses synthetic
    // sources, and only ~commander's commands are executed.
    BaseInterlock::Hooks hooks;
    hooks.inhibit = [this](const std::string& why) { driver_->inhibit(why); };
    hooks.block = [this](const std::string& why) { driver_->block(why); };
    hooks.unblock = [this] { driver_->unblock(); };
    hooks.hold = [this](double seconds) { driver_->holdUntil(now() + seconds); };
    interlock_.init(nh, pnh, link_name_, transport == "socketcan", hooks);
    enable_srv_ = nh.advertiseService("base/enable_can_mode", &RangerBaseNodelet::enableCanMode, this);
    // The send tick runs on a thread of the driver's own (callback_thread.h): the 0x111 stream waits behind no
    // other nodelet's callback, and its command timeout stops the base even if the control thread hangs. The
    // commands come in on the control thread (~control_thread), shared in one manager with the controllers and
    // the supervisor, so a command from the supervisor's callback reaches the driver without a wake-up; for an
    // empty name they come in on the send thread. The battery, diagnostics and the synthetic-source guard stay
    // on the nodelet's queue; what they share is the driver (locked) and the timing (timing_mutex_).
    std::string control_thread;
    pnh.param<std::string>("control_thread", control_thread, kSharedControlThread);
    send_ = controlThread("", "fw_base_send");
    commands_ = control_thread.empty() ? send_ : CallbackThread::shared(control_thread);
    ros::NodeHandle send_nh = send_->nodeHandle(nh);
    cmd_sub_ = commands_->nodeHandle(nh).subscribe("base/cmd", 5, &RangerBaseNodelet::cmdCb, this, ros::TransportHints().tcpNoDelay());
    running_ = true;
    rx_ = std::thread(&RangerBaseNodelet::receiveLoop, this);  // blocking reads never run on the callback queue
    // With ~phase_lock the send tick's phase follows the commands' (core::SendPhase): each 0x111 goes out
    // send_delay after the latest recent command's arrival (at most send_delay_max after the expected one),
    // instead of 0-20 ms after it at random, every interval within 10 % of the period. Without it the SendPhase
    // is disabled and the timer is never re-armed.
    phase_ = core::SendPhase(1.0 / rate_, phase_lock_ ? send_delay_ : -1.0, 0.1, 0.5, send_delay_max_);
    // the base watchdog stays strict: a late tick counts its lateness (the base is the last line)
    timer_.start(*send_, send_nh, 1.0 / rate_, [this](double lateness) { tick(lateness); });
    slow_timer_.start(nh, 0.1, [this](double /*lateness*/) { slowTick(); });
  }

  // The driver's clock, for its command watchdog, feedback freshness and re-enable timing: monotonic always, so
  // a wall-clock step never makes a stale command fresh; CAN timing is physical, even under a simulated clock.
  static double now() { return steadySeconds(); }

  void cmdCb(const ros::MessageEvent<const geometry_msgs::TwistStamped>& e) {
    const geometry_msgs::TwistStamped::ConstPtr& msg = e.getConstMessage();
    if (!interlock_.accept(e.getPublisherName(), now())) {
      NODELET_ERROR_THROTTLE(1.0, "ranger_base: a command from %s, not from %s: ignored, the base stops",
                             e.getPublisherName().c_str(), interlock_.commander().c_str());
      return;
    }
    const double v = msg->twist.linear.x, w = msg->twist.angular.z;
    if (!std::isfinite(v) || !std::isfinite(w) || !std::isfinite(msg->twist.linear.y))
      NODELET_WARN_THROTTLE(1.0, "ranger_base: non-finite command rejected; sending zero");
    driver_->setCommand(v, w, now());
    std::lock_guard<std::mutex> lock(timing_mutex_);
    phase_.onCommand(watchdogNow());
    cmd_stamp_ = msg->header.stamp;
    cmd_arrival_ = (ros::Time::now() - msg->header.stamp).toSec();
    cmd_new_ = true;
  }

  // An operator's act after the remote handed control back: ask for CAN command mode again. The walker stays
  // disarmed until armed again (the base's fault latched in the supervisor).
  bool enableCanMode(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::string why;
    res.success = driver_->enableCanMode(&why);
    res.message = res.success ? "CAN command mode asked for; arm the walker again once the base is ready" : why;
    NODELET_INFO("ranger_base: enable_can_mode: %s", res.message.c_str());
    return true;
  }

  // One CommandTiming per frame: how old the command's newest sensor sample is as the frame goes out.
  void publishTiming() {
    std::lock_guard<std::mutex> lock(timing_mutex_);
    if (!publish_timing_ || cmd_stamp_.isZero()) return;
    CommandTiming::Ptr m(new CommandTiming);
    m->header.stamp = cmd_stamp_;
    m->arrival_latency = cmd_arrival_;
    m->frame_age = (ros::Time::now() - cmd_stamp_).toSec();
    m->first_frame = cmd_new_;
    cmd_new_ = false;
    timing_pub_.publish(CommandTiming::ConstPtr(m));
  }

  // Opens the link, reads frames, and reopens it after the interface went down, without restarting the manager. A
  // bus-off is reported (error frames), not cleared: the interface's own restart-ms does that (doc/can.md).
  void receiveLoop() {
    if (realtime_priority_ > 0) {
      std::string why;
      if (io::setRealtimePriority(realtime_priority_, &why)) NODELET_INFO("ranger_base: receive thread at %s", io::currentScheduling().c_str());
      else NODELET_WARN("ranger_base: receive thread stays at normal priority: %s", why.c_str());
    }
    io::CanFrame f;
    while (running_) {
      if (!bus_->isOpen()) {
        std::string error;
        if (!bus_->open(&error)) {
          NODELET_ERROR_THROTTLE(5.0, "ranger_base: cannot open %s (%s); retrying every %.1f s", link_name_.c_str(),
                                 error.c_str(), reconnect_period_);
          for (double t = 0; t < reconnect_period_ && running_; t += 0.05) std::this_thread::sleep_for(std::chrono::milliseconds(50));
          continue;
        }
        NODELET_INFO("ranger_base: %s open", link_name_.c_str());
      }
      uint32_t detail = 0;
      switch (bus_->receive(&f, 50, &detail)) {
        case io::CanRead::Frame:
          driver_->onFrame(f, now());
          break;
        case io::CanRead::BusError:
          driver_->onBusError(now(), detail);
          NODELET_WARN_THROTTLE(1.0, "ranger_base: CAN error frame (class 0x%x)", detail);
          break;
        case io::CanRead::Closed:
          NODELET_ERROR("ranger_base: %s went down; reconnecting", link_name_.c_str());
          bus_->close();
          break;
        case io::CanRead::Timeout:
          break;
      }
    }
  }

  void tick(double lateness) {
    const double t = now();
    driver_->tick(t);
    if (phase_lock_) {
      // the next frame from this tick's scheduled instant (a late tick does not push the stream back)
      std::lock_guard<std::mutex> lock(timing_mutex_);
      const double at = watchdogNow(), scheduled = at - lateness;
      timer_.rearm(std::max(0.001, phase_.next(scheduled) - at));
    }
    publishTiming();
    const io::RangerStatus s = driver_->status(t);
    publishHealth(s);
    // odometry integrates the time the graph runs on (simulated in a trial), the CAN timing above is physical
    const double t_odom = watchdogNow();
    double dt = last_tick_ > 0 ? t_odom - last_tick_ : 1.0 / rate_;
    last_tick_ = t_odom;
    if (!(dt > 0.0) || dt > 0.1) dt = 1.0 / rate_;
    if (s.feedback_fresh) odom_.update(s.feedback.motion, s.feedback.mode.motion_mode, dt, cfg_.geometry);
    nav_msgs::Odometry::Ptr o(new nav_msgs::Odometry);
    o->header.stamp = ros::Time::now();
    o->header.frame_id = odom_frame_;
    o->child_frame_id = base_frame_;
    o->pose.pose.position.x = odom_.x;
    o->pose.pose.position.y = odom_.y;
    o->pose.pose.orientation.z = std::sin(odom_.yaw / 2);
    o->pose.pose.orientation.w = std::cos(odom_.yaw / 2);
    o->twist.twist.linear.x = odom_.v;
    o->twist.twist.angular.z = odom_.omega;
    if (publish_tf_) {
      geometry_msgs::TransformStamped t;
      t.header = o->header;
      t.child_frame_id = base_frame_;
      t.transform.translation.x = odom_.x;
      t.transform.translation.y = odom_.y;
      t.transform.rotation = o->pose.pose.orientation;
      tf_.sendTransform(t);
    }
    odom_pub_.publish(nav_msgs::Odometry::ConstPtr(o));
  }

  void slowTick() {
    interlock_.check(cmd_sub_, now());  // the master's answer on this queue, never on the send thread
    const io::RangerStatus s = driver_->status(now());
    if (s.feedback_fresh) {
      sensor_msgs::BatteryState::Ptr b(new sensor_msgs::BatteryState);
      b->header.stamp = ros::Time::now();
      b->voltage = static_cast<float>(s.feedback.bms.voltage > 0 ? s.feedback.bms.voltage : s.feedback.system.battery_voltage);
      b->current = static_cast<float>(s.feedback.bms.current);
      b->temperature = static_cast<float>(s.feedback.bms.temperature);
      b->percentage = s.feedback.bms.soc / 100.0f;
      b->present = true;
      b->power_supply_technology = sensor_msgs::BatteryState::POWER_SUPPLY_TECHNOLOGY_LION;
      battery_pub_.publish(sensor_msgs::BatteryState::ConstPtr(b));
    }
    updater_->update();
  }

  // Evaluated every send period, published on every change and at 10 Hz otherwise: the safety layer must
  // learn of a fault within one period, not one diagnostics cycle.
  void publishHealth(const io::RangerStatus& s) {
    if (!have_healthy_ || s.healthy != last_healthy_ || ++healthy_ticks_ % 5 == 0) {
      std_msgs::Bool::Ptr h(new std_msgs::Bool);
      h->data = s.healthy;
      healthy_pub_.publish(std_msgs::Bool::ConstPtr(h));
    }
    if (have_healthy_ && s.healthy != last_healthy_) {
      if (s.healthy) NODELET_INFO("ranger_base: healthy again");
      else NODELET_WARN("ranger_base: unhealthy: %s", s.reason.c_str());
    }
    have_healthy_ = true;
    last_healthy_ = s.healthy;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& d) {
    const double t = now();
    const io::RangerStatus s = driver_->status(t);
    if (s.healthy) d.summary(diagnostic_msgs::DiagnosticStatus::OK, "base ready, CAN command mode");
    else d.summary(diagnostic_msgs::DiagnosticStatus::ERROR, s.reason);
    const double span = t - last_diag_time_;
    const double tx_rate = span > 0 ? (s.frames_sent - last_sent_) / span : 0.0;
    const double rx_rate = span > 0 ? (s.frames_received - last_received_) / span : 0.0;
    last_diag_time_ = t;
    last_sent_ = s.frames_sent;
    last_received_ = s.frames_received;
    d.add("link", link_name_);
    d.add("vehicle_state", static_cast<int>(s.feedback.system.vehicle_state));
    d.add("control_mode", static_cast<int>(s.feedback.system.control_mode));
    d.add("error_code", s.feedback.system.error_code);
    d.add("motion_mode", static_cast<int>(s.feedback.mode.motion_mode));
    for (int i = 0; i < 8; ++i) d.addf("driver_state_" + std::to_string(i + 1), "0x%02x", s.feedback.actuator_ls[i].driver_state);
    d.addf("tx_rate_hz", "%.1f", tx_rate);
    d.addf("rx_rate_hz", "%.1f", rx_rate);
    d.add("send_failures", s.send_failures);
    d.add("bus_errors", s.bus_errors);
    d.add("unknown_ids", s.unknown_ids);
    d.add("bad_dlc", s.bad_dlc);
    d.add("rejected_commands", s.rejected_commands);
    d.add("zero_frames_after_timeout", s.zero_frames_timeout);
    d.add("can_mode_reenables_sent", s.reenables_sent);
    d.add("fell_out_of_can_mode", s.fell_out_of_can_mode);
    d.add("held_spot_turns", s.held_spot_turns);
    d.add("commander", interlock_.commander());
    d.add("intruder", interlock_.intruders().empty() ? std::string("none") : interlock_.intruders());
    d.add("remote_took_over", s.remote_took_over);
    std::lock_guard<std::mutex> lock(timing_mutex_);
    d.add("phase_locked", phase_.locked());
    d.addf("send_delay_ms", "%.2f", 1e3 * phase_.delay());
  }

  // first, so they are let go last: the subscription and the timer on them go before them
  std::shared_ptr<CallbackThread> send_, commands_;
  io::RangerDriverConfig cfg_;
  std::unique_ptr<io::CanBus> bus_;
  std::unique_ptr<io::RangerDriver> driver_;
  std::string link_name_, odom_frame_, base_frame_;
  double rate_{50.0}, reconnect_period_{1.0};
  bool phase_lock_{true};
  double send_delay_{0.002};      // [s] after the latest recent command's arrival, relative to the grid
  double send_delay_max_{0.009};  // [s] after a command's expected arrival, at most
  core::SendPhase phase_{0.02, 0.002};
  bool publish_tf_{false};
  core::Odometry2D odom_;
  std::atomic<bool> running_{false};
  int realtime_priority_{0};
  std::thread rx_;
  ros::Publisher odom_pub_, battery_pub_, healthy_pub_, timing_pub_;
  std::mutex timing_mutex_;
  ros::Time cmd_stamp_;
  double cmd_arrival_{0};
  bool cmd_new_{false}, publish_timing_{false};
  ros::Subscriber cmd_sub_;
  BaseInterlock interlock_;
  ros::ServiceServer enable_srv_;
  WatchdogTimer timer_, slow_timer_;
  double last_tick_{0.0};
  tf2_ros::TransformBroadcaster tf_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  bool have_healthy_{false}, last_healthy_{false};
  unsigned long healthy_ticks_{0}, last_sent_{0}, last_received_{0};
  double last_diag_time_{0};
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::RangerBaseNodelet, nodelet::Nodelet)
