#pragma once
// What the two controller nodelets share: input bookkeeping with freshness, the fixed-rate control timer,
// live reconfiguration that refuses inconsistent sets, the steering laws (made from the registry by name and
// configured from the same config, core/control/steering_law.h), and the command/state outputs.
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/TwistStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include <algorithm>
#include <boost/thread/recursive_mutex.hpp>
#include <cmath>
#include <map>
#include <memory>

#include "fuzzy_walker/ControllerState.h"
#include "fuzzy_walker/HandleInput.h"
#include "fuzzy_walker/core/reconfigure_guard.h"
#include "fuzzy_walker/core/step_scheduler.h"
#include "fuzzy_walker/core/control/walker_controller.h"
#include "fuzzy_walker/ros/callback_thread.h"
#include "fuzzy_walker/ros/config_params.h"
#include "fuzzy_walker/ros/conversions.h"
#include "fuzzy_walker/ros/watchdog_clock.h"

namespace fuzzy_walker {

template <class Config>
class ControllerNodelet : public nodelet::Nodelet {
 public:
  ~ControllerNodelet() override { stopControl(); }

 protected:
  /// No handle sample or tick runs after this returns. A derived class whose complete() reads its own members
  /// calls it first in its destructor: the control thread would otherwise run on while they are destroyed.
  /// (On a shared thread the other nodelets' callbacks go on: only this controller's leave it. Both waits are
  /// for a callback in progress, which may need config_mutex_, so this is never called holding it.)
  void stopControl() {
    timer_.stop();
    handle_sub_.shutdown();
  }
  /// The steering law `c` puts in force (a registered name, core::steeringLawNames()).
  virtual std::string lawName(const Config& c) const = 0;
  /// Which arm works, for the laws this controller makes (set before start()).
  core::SteeringContext law_context_;

  /// The configuration `c` in force: the controller's shared parameters and the law it names, made on first use
  /// and kept (switching back and forth keeps what a law learnt). False with the reason, and nothing changed, if
  /// either is unusable.
  bool apply(const Config& c, std::string* why) {
    const ConfigParams<Config> params(c);
    core::WalkerControllerParams wp;
    if (!core::readWalkerControllerParams(params, &wp, why)) return false;
    const std::string bad = core::validate(wp);
    if (!bad.empty()) {
      *why = bad;
      return false;
    }
    const std::string name = lawName(c);
    auto it = laws_.find(name);
    std::shared_ptr<core::SteeringLaw> law = it != laws_.end() ? it->second : std::shared_ptr<core::SteeringLaw>(
                                                                                  core::makeSteeringLaw(name, law_context_));
    if (!law) {
      std::string known;
      for (const std::string& n : core::steeringLawNames()) known += (known.empty() ? "" : ", ") + n;
      *why = "no steering law '" + name + "' (registered: " + known + ")";
      return false;
    }
    if (!law->configure(params, why)) return false;
    controller_.configure(wp, why);  // validated above: cannot fail
    laws_[name] = law;
    if (law != controller_.law()) {
      if (controller_.law()) NODELET_INFO("%s: steering law now %s", getName().c_str(), name.c_str());
      controller_.setLaw(law);
    }
    return true;
  }
  /// Every law made so far back to its calibration (a new participant or session); what each says it undid.
  std::string resetLearning() {
    std::string said;
    for (auto& kv : laws_) {
      const std::string m = kv.second->resetLearning();
      if (!m.empty()) said += (said.empty() ? "" : "; ") + kv.first + ": " + m;
    }
    return said.empty() ? "nothing learnt to reset" : said;
  }
  /// Adds what the derived controller knows (e.g. the abduction) to the input of this period.
  /// `now` is on the watchdog clock (watchdog_clock.h); `tick_lateness`: how late a timer tick runs (0 on a sample).
  /// An input's freshness discounts the larger of it and stallSince() the input's mark (freshWithin()).
  virtual void complete(core::ControlInput* /*in*/, double /*now*/, double /*tick_lateness*/) {}
  /// Every callback of the controller calls this at `now` (watchdog clock); the value is the input's mark.
  /// (An input may arrive before the watchdog exists: the derived class subscribes before start(), and a lazy
  /// controller has none until its first subscriber; no stall can have happened before it.)
  double markCallback(double now) { return stall_ ? stall_->onCallback(now) : 0.0; }
  /// How long this controller did not run since an input's mark [s] (core::StallClock).
  double stallSince(double mark) const { return stall_ ? stall_->since(mark) : 0.0; }
  virtual std::string commandTopic() const = 0;
  virtual std::string stateTopic() const = 0;
  /// True: the controller runs only while its command or state topic has a subscriber (the baseline beside the
  /// commanding law, which only a recording reads); from rest each time it starts.
  virtual bool lazy() const { return false; }

  void start() {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("base_frame", base_frame_, "base_link");
    pnh.param("rate", rate_, 50.0);
    // A gap in the F/T input up to handle_timeout holds the last sample and keeps the laws' state (a stall of
    // the machine, a late packet); a longer one is a fault: zero and the laws reset (core::WalkerController).
    pnh.param("handle_timeout", handle_timeout_, 0.1);
    if (!std::isfinite(rate_) || rate_ < 1.0 || rate_ > 1000.0 || !std::isfinite(handle_timeout_) || handle_timeout_ <= 0.0) {
      NODELET_FATAL("%s: rate must be in [1, 1000] Hz and handle_timeout > 0 s; not starting", getName().c_str());
      return;
    }
    // ft/handle and the watchdog tick run on the control thread (~control_thread, callback_thread.h): shared
    // with the supervisor and the base's commands in one manager, or the controller's own for an empty name. The
    // other callbacks stay on the nodelet's queue, and every callback takes config_mutex_.
    std::string control_thread;
    pnh.param<std::string>("control_thread", control_thread, kSharedControlThread);
    control_ = controlThread(control_thread, "fw_" + shortName());
    control_nh_ = control_->nodeHandle(nh);
    if (lazy()) {
      // the connection callbacks run on this nodelet's queue (the samples and the ticks on the control thread)
      ros::SubscriberStatusCallback changed = [this](const ros::SingleSubscriberPublisher&) { updateActive(); };
      cmd_pub_ = nh.advertise<geometry_msgs::TwistStamped>(commandTopic(), 10, changed, changed);
      state_pub_ = nh.advertise<ControllerState>(stateTopic(), 10, changed, changed);
    } else {
      cmd_pub_ = nh.advertise<geometry_msgs::TwistStamped>(commandTopic(), 10);
      state_pub_ = nh.advertise<ControllerState>(stateTopic(), 10);
    }
    server_ = std::make_shared<dynamic_reconfigure::Server<Config>>(config_mutex_, getPrivateNodeHandle());
    server_->setCallback([this](Config& c, uint32_t) { reconfigure(c); });
    if (!lazy()) activate();
    // the Control entry of the walker's diagnostics
    updater_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    updater_->setHardwareID("controller");
    updater_->add("controller", this, &ControllerNodelet::diagnose);
    diag_timer_ = nh.createSteadyTimer(ros::WallDuration(1.0), [this](const ros::SteadyTimerEvent&) { updater_->update(); });
  }

  // From rest: a new scheduler and stall clock, no sample, the laws reset; then the input and the watchdog.
  void activate() {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);  // an input callback may be running
    scheduler_.reset(new core::StepScheduler(rate_, core::StepScheduler::Mode::PerPeriod));
    // the watchdog timer runs every period, so a gap of two is this process not running (core::StallClock)
    stall_.reset(new core::StallClock(2.0 / rate_));
    handle_.reset();
    controller_.reset();
    handle_sub_ = control_nh_.subscribe("ft/handle", 20, &ControllerNodelet::handleCb, this, ros::TransportHints().tcpNoDelay());
    timer_.start(*control_, control_nh_, 1.0 / rate_, [this](double lateness) { tick(lateness); });
    active_ = true;
  }

  // lazy(): running while someone reads the command or the state. The connection callbacks run one at a time on
  // the nodelet's queue, so only they change active_ and the subscription.
  void updateActive() {
    const bool wanted = cmd_pub_.getNumSubscribers() + state_pub_.getNumSubscribers() > 0;
    if (wanted && !active_) {
      activate();
    } else if (!wanted && active_) {
      {
        boost::recursive_mutex::scoped_lock lock(config_mutex_);
        active_ = false;  // a sample or tick already queued does nothing
      }
      // Outside the lock: shutting down waits for a callback in progress on the control thread, which may be
      // waiting for config_mutex_.
      handle_sub_.shutdown();
      timer_.stop();
    }
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& d) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    const ros::SteadyTime now = ros::SteadyTime::now();
    const double span = last_diag_.isZero() ? 0.0 : (now - last_diag_).toSec();
    const double rate = span > 0 ? (steps_ - diag_steps_) / span : 0.0;
    last_diag_ = now;
    diag_steps_ = steps_;
    const std::string law = controller_.law() ? controller_.law()->name() : "none";
    d.add("active", active_);
    if (!active_) {
      d.summary(diagnostic_msgs::DiagnosticStatus::OK, "idle: nobody subscribes to " + cmd_pub_.getTopic() + " or " +
                                                           state_pub_.getTopic());
      return;
    }
    if (!guard_.applied()) d.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no valid configuration: commanding zero");
    else if (steps_ == 0 || rate < 0.5 * rate_) d.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "not stepping at its rate");
    else if (!last_handle_valid_) d.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no handle input: commanding zero");
    else if (last_note_.rfind("abduction invalid", 0) == 0) d.summary(diagnostic_msgs::DiagnosticStatus::WARN, last_note_);
    else d.summary(diagnostic_msgs::DiagnosticStatus::OK, law + " law in force");
    d.add("law", law);
    d.add("torque_source", core::torqueSourceName(controller_.params().torque_source));
    d.addf("command_rate_hz", "%.1f", rate);
    d.add("handle_valid", last_handle_valid_);
    d.add("angle_valid", last_angle_valid_);
    d.add("note", last_note_);
    d.add("law_resets", controller_.resets());
    d.add("adaptation", last_steering_.adaptation);
    d.addf("middle_offset_deg", "%.2f", last_steering_.middle_offset_deg);
  }

  // An inconsistent set is refused whole and the configuration in force reported back (core::ReconfigureGuard).
  void reconfigure(Config& c) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    std::string why;
    if (!guard_.update(c, [this](const Config& x, std::string* w) { return apply(x, w); }, &why))
      NODELET_ERROR("%s: configuration refused, the one in force stays: %s", getName().c_str(), why.c_str());
  }

  // The F/T sample nearest each control instant runs the step at once (core::StepScheduler, per period).
  void handleCb(const HandleInput::ConstPtr& msg) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    if (!active_) return;
    handle_ = msg;
    const double now = watchdogNow();
    handle_received_ = now;
    handle_mark_ = markCallback(now);
    if (scheduler_->onSample(now)) step(now);
  }

  // The timer is the watchdog: once samples have stopped for a period it steps on every tick (the core then
  // commands zero), so the base keeps getting commands at the configured rate.
  void tick(double lateness) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    if (!active_) return;
    const double now = watchdogNow();
    markCallback(now);
    if (scheduler_->onTimer(now)) step(now, lateness);
  }

  // A handle sample is fresh within handle_timeout of its arrival, on the watchdog clock, so neither a wall-clock
  // step nor a gap longer than that makes old input count; a negative age (the clock went back under a
  // simulated clock) is no fresher. A stall of this process is not the sensor's fault: after one, the tick and
  // the queued samples race, so the age does not count how long this controller did not run since the sample
  // arrived, nor a late tick's lateness (freshWithin, core::StallClock).
  void step(double now, double tick_lateness = 0.0) {
    const double dt = scheduler_->step(now);
    core::ControlInput in;
    const double lateness = std::max(tick_lateness, stallSince(handle_mark_));
    in.handle_valid = handle_ && guard_.applied() && freshWithin(now, handle_received_, lateness, handle_timeout_);
    if (in.handle_valid) {
      in.push_force = handle_->push_force;
      in.yaw_torque = handle_->yaw_torque;
      in.grip_torque = handle_->grip_torque;
      in.contact = contactOf(*handle_);
    }
    complete(&in, now, tick_lateness);
    const core::ControlOutput out = controller_.step(in, dt);
    ++steps_;
    last_handle_valid_ = in.handle_valid;
    last_angle_valid_ = in.angle_valid;
    last_note_ = out.note;
    last_steering_ = out.steering;

    geometry_msgs::TwistStamped::Ptr cmd(new geometry_msgs::TwistStamped);
    // stamped with the newest sensor sample behind it, so downstream can tell how old the command's data is
    cmd->header.stamp = in.handle_valid && !handle_->header.stamp.isZero() ? handle_->header.stamp : ros::Time::now();
    cmd->header.frame_id = base_frame_;
    cmd->twist.linear.x = out.linear;
    cmd->twist.angular.z = out.angular;
    cmd_pub_.publish(geometry_msgs::TwistStamped::ConstPtr(cmd));

    ControllerState::Ptr s(new ControllerState);
    s->header = cmd->header;
    s->controller = controller_.law() ? controller_.law()->name() : "none";
    s->handle_valid = in.handle_valid;
    s->angle_valid = in.angle_valid;
    s->push_force = in.push_force;
    s->yaw_torque = out.torque_filtered;
    s->torque_source = core::torqueSourceName(controller_.params().torque_source);
    s->angle_deg = in.angle_deg;
    for (int a = 0; a < 3; ++a)
      for (int t = 0; t < 3; ++t) s->rule_activation[3 * a + t] = out.steering.fuzzy.activation[a][t];
    for (int k = 0; k < 5; ++k) s->steer_strength[k] = out.steering.fuzzy.steer_strength[k];
    s->linear_x = out.linear;
    s->angular_z_dps = out.angular * 180.0 / M_PI;  // the state message is read by people: deg/s
    s->note = out.note;
    s->contact = static_cast<uint8_t>(in.contact);
    s->resets = static_cast<uint32_t>(controller_.resets());
    s->adaptation = out.steering.adaptation;
    s->middle_centre_deg = out.steering.middle_centre_deg;
    s->middle_offset_deg = out.steering.middle_offset_deg;
    s->adapting = out.steering.adapting;
    state_pub_.publish(ControllerState::ConstPtr(s));
  }

  core::WalkerController controller_;
  std::string base_frame_;
  double rate_{50.0}, handle_timeout_{0.1};
  boost::recursive_mutex config_mutex_;

 private:
  /// "fw_<nodelet name>", cut to the 15 characters a thread name has
  std::string shortName() const {
    std::string n = getName();
    n = n.substr(n.find_last_of('/') + 1);
    return n.substr(0, 12);
  }

  // declared before the subscription and the timer on its queue, so they are destroyed before it
  std::shared_ptr<CallbackThread> control_;
  ros::NodeHandle control_nh_;
  std::shared_ptr<dynamic_reconfigure::Server<Config>> server_;
  core::ReconfigureGuard<Config> guard_{Config::__getDefault__()};
  std::unique_ptr<core::StepScheduler> scheduler_;
  bool active_{false};
  HandleInput::ConstPtr handle_;
  double handle_received_{0.0};
  std::unique_ptr<core::StallClock> stall_;
  double handle_mark_{0.0};  // the stall total when the handle sample arrived
  ros::Publisher cmd_pub_, state_pub_;
  ros::Subscriber handle_sub_;
  WatchdogTimer timer_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::SteadyTimer diag_timer_;
  ros::SteadyTime last_diag_;
  unsigned long steps_{0}, diag_steps_{0};
  bool last_handle_valid_{false}, last_angle_valid_{false};
  std::string last_note_;
  core::SteeringReport last_steering_;
  std::map<std::string, std::shared_ptr<core::SteeringLaw>> laws_;  // made so far, by name
};

}  // namespace fuzzy_walker
