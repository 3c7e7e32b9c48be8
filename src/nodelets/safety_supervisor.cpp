// Safety supervisor: owns the final command between the controllers and the base. Starts disarmed and passes
// motion only once a person arms it (safety/arm) with every arming condition holding; a latching fault (e-stop,
// base fault, stale or unhealthy F/T input, overload, a bad command or a second commander, a stall) disarms it
// until armed again. Stops without disarming for no hand on the handle or a doubtful contact; drives straight and
// slow when vision is lost; limits speed, acceleration and jerk, within a ceiling fixed at launch.
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/TwistStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>

#include <algorithm>
#include <boost/thread/recursive_mutex.hpp>
#include <cmath>
#include <map>
#include <memory>
#include <pluginlib/class_list_macros.hpp>
#include <sstream>

#include "fuzzy_walker/Abduction.h"
#include "fuzzy_walker/HandleInput.h"
#include "fuzzy_walker/SafetyConfig.h"
#include "fuzzy_walker/SafetyState.h"
#include "fuzzy_walker/core/reconfigure_guard.h"
#include "fuzzy_walker/core/safety/supervisor.h"
#include "fuzzy_walker/core/step_scheduler.h"
#include "fuzzy_walker/ros/conversions.h"
#include "fuzzy_walker/ros/callback_thread.h"
#include "fuzzy_walker/ros/watchdog_clock.h"

namespace fuzzy_walker {

class SafetySupervisorNodelet : public nodelet::Nodelet {
 public:
  // Before anything its callbacks touch goes: on a shared control thread only this nodelet's callbacks leave it
  // (each shutdown waits for its callback in progress).
  ~SafetySupervisorNodelet() override {
    timer_.stop();
    cmd_sub_.shutdown();
    for (ros::Subscriber& s : subs_) s.shutdown();
  }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param("rate", rate_, 50.0);
    pnh.param("require_base", in_.require_base, true);
    pnh.param<std::string>("base_frame", base_frame_, "base_link");
    pnh.param("allow_multiple_commanders", allow_multiple_commanders_, false);
    pnh.param<std::string>("base_link", expected_link_, "");
    if (!(rate_ >= 20.0 && rate_ <= 500.0)) {
      NODELET_FATAL("safety_supervisor: rate must be 20-500 Hz; not starting, so nothing reaches cmd/safe");
      return;
    }
    // the longest stall of this stage that is not a fault (its freshness checks excuse one period of it); a
    // longer one disarms
    double max_stall = core::SafetySupervisor::kDefaultMaxStall;
    pnh.param("max_stall", max_stall, max_stall);
    if (!std::isfinite(max_stall) || max_stall < 1.0 / rate_ || max_stall > 0.5) {
      NODELET_FATAL("safety_supervisor: max_stall must be one control period to 0.5 s; not starting");
      return;
    }
    supervisor_ = core::SafetySupervisor(1.0 / rate_, max_stall);
    if (!readCeiling(pnh)) return;
    scheduler_.reset(new core::StepScheduler(rate_, core::StepScheduler::Mode::EverySample));
    // the watchdog timer runs every period, so a gap of two is this process not running (core::StallClock)
    stall_.reset(new core::StallClock(2.0 / rate_));
    cmd_pub_ = nh.advertise<geometry_msgs::TwistStamped>("cmd/safe", 10);
    state_pub_ = nh.advertise<SafetyState>("safety/state", 10, true);
    server_ = std::make_shared<dynamic_reconfigure::Server<SafetyConfig>>(config_mutex_, pnh);
    server_->setCallback([this](SafetyConfig& c, uint32_t) { reconfigure(c); });
    // The commands, the handle samples (in the order they came) and the watchdog tick run on the control
    // thread (~control_thread, callback_thread.h): in one manager the controllers' too, so a command runs here
    // as soon as the controller's step that published it returns; for an empty name a thread of the
    // supervisor's own. The health, vision and e-stop inputs stay on the nodelet's queue. Every callback takes
    // config_mutex_.
    std::string control_thread;
    pnh.param<std::string>("control_thread", control_thread, kSharedControlThread);
    control_ = controlThread(control_thread, "fw_supervisor");
    ros::NodeHandle control_nh = control_->nodeHandle(nh);
    cmd_sub_ = control_nh.subscribe("cmd/vel", 5, &SafetySupervisorNodelet::cmdCb, this, ros::TransportHints().tcpNoDelay());
    subs_.push_back(control_nh.subscribe("ft/handle", 20, &SafetySupervisorNodelet::handleCb, this, ros::TransportHints().tcpNoDelay()));
    subs_.push_back(nh.subscribe<std_msgs::Bool>("ft/healthy", 5, [this](const std_msgs::Bool::ConstPtr& m) {
      boost::recursive_mutex::scoped_lock lock(config_mutex_);
      in_.ft_healthy = m->data;
      in_.ft_healthy_time = now();
      stall_->onCallback(in_.ft_healthy_time);
    }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    subs_.push_back(nh.subscribe<std_msgs::Bool>("base/healthy", 5, [this](const std_msgs::Bool::ConstPtr& m) {
      boost::recursive_mutex::scoped_lock lock(config_mutex_);
      in_.base_healthy = m->data;
      in_.base_time = now();
      stall_->onCallback(in_.base_time);
    }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    subs_.push_back(nh.subscribe<Abduction>("intent/abduction", 5, [this](const Abduction::ConstPtr& m) {
      boost::recursive_mutex::scoped_lock lock(config_mutex_);
      in_.vision_valid = m->valid;
      in_.vision_time = now();
      abduction_side_ = m->side;
      stall_->onCallback(in_.vision_time);
    }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    // the link the base is on (latched): arming checks it against the launch's ~base_link
    subs_.push_back(nh.subscribe<std_msgs::String>("base/interface", 1, [this](const std_msgs::String::ConstPtr& m) {
      boost::recursive_mutex::scoped_lock lock(config_mutex_);
      base_link_ = m->data;
    }));
    subs_.push_back(nh.subscribe("safety/estop", 5, &SafetySupervisorNodelet::estopCb, this, ros::TransportHints().tcpNoDelay()));
    engage_srv_ = nh.advertiseService("safety/engage_estop", &SafetySupervisorNodelet::engage, this);
    release_srv_ = nh.advertiseService("safety/release_estop", &SafetySupervisorNodelet::release, this);
    arm_srv_ = nh.advertiseService("safety/arm", &SafetySupervisorNodelet::arm, this);
    disarm_srv_ = nh.advertiseService("safety/disarm", &SafetySupervisorNodelet::disarm, this);
    check_srv_ = nh.advertiseService("safety/check_arming", &SafetySupervisorNodelet::checkArming, this);
    timer_.start(*control_, control_nh, 1.0 / rate_, [this](double lateness) { tick(lateness); });
    // the Safety entry of the walker's diagnostics
    updater_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    updater_->setHardwareID("safety");
    updater_->add("safety", this, &SafetySupervisorNodelet::diagnose);
    diag_timer_ = nh.createSteadyTimer(ros::WallDuration(1.0), [this](const ros::SteadyTimerEvent&) { updater_->update(); });
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& d) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    using diagnostic_msgs::DiagnosticStatus;
    const std::string rule = core::safetyRuleName(last_rule_);
    if (last_rule_ == core::SafetyRule::Ok) d.summary(DiagnosticStatus::OK, "ok");
    else if (last_rule_ == core::SafetyRule::ContactDoubtful) d.summary(DiagnosticStatus::OK, "hand contact doubtful: stopping");
    else if (last_rule_ == core::SafetyRule::NoHand) d.summary(DiagnosticStatus::OK, "no hand on the handle: standing still");
    else if (last_rule_ == core::SafetyRule::VisionDegraded) d.summary(DiagnosticStatus::WARN, rule + ": " + last_reason_);
    else if (last_rule_ == core::SafetyRule::Disarmed && last_latched_.empty())
      d.summary(DiagnosticStatus::WARN, rule + ": " + last_reason_);
    else d.summary(DiagnosticStatus::ERROR, rule + ": " + last_reason_);
    d.add("rule", rule);
    d.add("reason", last_reason_);
    d.add("armed", supervisor_.armed());
    d.add("latched", last_latched_);
    d.add("estop", in_.estop);
    d.add("commanders", in_.commanders);
  }

  // The launch ceiling (core::checkCeiling): ~ceiling/<cfg key> for any Safety.cfg key, read once here; a key
  // not given is capped at its value at launch. A ceiling outside the cfg's range, or launch values already
  // past it, is a launch error: the supervisor commands zero until a set within the ceiling is accepted.
  bool readCeiling(ros::NodeHandle& pnh) {
    SafetyConfig launch = SafetyConfig::__getDefault__();
    launch.__fromServer__(pnh);
    SafetyConfig ceiling = launch;
    ceiling.__fromServer__(ros::NodeHandle(pnh, "ceiling"));
    const std::string bad = core::validate(params(ceiling));
    if (!bad.empty()) {
      NODELET_FATAL("safety_supervisor: ~ceiling is not a usable set (%s); not starting, so nothing reaches cmd/safe",
                    bad.c_str());
      return false;
    }
    ceiling_ = params(ceiling);
    return true;
  }

  // every freshness judgement is on the watchdog clock (monotonic on the walker, ROS time in a simulation)
  static double now() { return watchdogNow(); }

  static constexpr double kDeg = M_PI / 180.0;  // Safety.cfg gives turn rates in deg/s, the core takes rad/s

  static core::SafetyParams params(const SafetyConfig& c) { return safetyParams(c); }

  // An out-of-range set is refused whole and the configuration in force reported back (core::ReconfigureGuard).
  void reconfigure(SafetyConfig& c) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    std::string why;
    auto apply = [this](const SafetyConfig& x, std::string* w) {
      const core::SafetyParams p = params(x);
      *w = core::checkCeiling(p, ceiling_);
      return w->empty() && supervisor_.configure(p, w);
    };
    if (!guard_.update(c, apply, &why))
      NODELET_ERROR("safety_supervisor: configuration refused, the one in force stays: %s", why.c_str());
  }

  // Each command is judged and forwarded when it arrives (no wait for a timer); the timer only steps when
  // commands stop, so the base then gets zeros at the nominal rate.
  void cmdCb(const ros::MessageEvent<const geometry_msgs::TwistStamped>& e) {
    const geometry_msgs::TwistStamped::ConstPtr& m = e.getConstMessage();
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    countCommanders(e.getPublisherName());
    in_.cmd_linear = m->twist.linear.x;
    in_.cmd_angular = m->twist.angular.z;
    if (!std::isfinite(m->twist.linear.y) || !std::isfinite(m->twist.linear.z)) in_.cmd_linear = NAN;
    in_.cmd_time = now();
    // after a stall of this process the controller's command can run before the queued handle samples: the
    // stall since the last one is not the sensor's fault (core::StallClock)
    stall_->onCallback(in_.cmd_time);
    if (scheduler_->onSample(in_.cmd_time)) step(m->header.stamp, stall_->since(handle_stall_mark_));
  }
  // Who publishes cmd/vel: the connected publishers (a second process shows up here as soon as it connects,
  // before it sends) and the callers seen in the last second (one more that sends without staying connected).
  // Nodelets in one manager share one publisher per topic, so this guards against other processes, which is
  // what reaches the master from the network.
  void countCommanders(const std::string& caller) {
    const double t = now();
    if (!caller.empty()) callers_[caller] = t;
    for (auto it = callers_.begin(); it != callers_.end();)
      it = t - it->second > 1.0 || t < it->second ? callers_.erase(it) : std::next(it);
    const int n = std::max(static_cast<int>(cmd_sub_.getNumPublishers()), static_cast<int>(callers_.size()));
    in_.commanders = allow_multiple_commanders_ ? std::min(n, 1) : n;
    if (n > 1 && !allow_multiple_commanders_) {
      std::ostringstream names;
      for (const auto& c : callers_) names << (names.tellp() > 0 ? ", " : "") << c.first;
      commanders_reason_ = std::to_string(n) + " publishers on cmd/vel (" + names.str() + ")";
      NODELET_ERROR_THROTTLE(2.0, "safety_supervisor: %s; stopping until one is left", commanders_reason_.c_str());
    }
  }

  void handleCb(const HandleInput::ConstPtr& m) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    in_.push_force = m->push_force;
    in_.vertical_load = m->vertical_load;
    // the load's rise on the samples' own stamps (the sensor's clock): delivery jitter is no rise
    in_.load_rate = load_rise_.update(m->vertical_load, m->header.stamp.isZero() ? now() : m->header.stamp.toSec());
    in_.tared = m->tared;
    handle_side_ = m->side;
    in_.handle_time = now();
    handle_stall_mark_ = stall_->onCallback(in_.handle_time);
    const core::Contact c = contactOf(*m);
    const bool changed = c != in_.contact;
    in_.contact = c;
    // a hand leaving the handle acts now, not at the next command: the turn ends in this callback
    if (changed && c != core::Contact::Held) step(ros::Time::now());
  }
  void estopCb(const std_msgs::Bool::ConstPtr& m) {
    if (m->data) setEstop(true, "e-stop topic");
  }
  bool engage(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    setEstop(true, "e-stop service");
    res.success = true;
    res.message = "e-stop engaged";
    return true;
  }
  bool release(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    setEstop(false, "release service");
    res.success = true;
    res.message = "e-stop released; the walker stays still until armed again (safety/arm)";
    return true;
  }

  // The profile's working side, from the parameter server: asked before config_mutex_ is taken, since a master
  // call under load can take longer than ft_timeout and the control thread's callbacks wait on that mutex.
  std::string profileSide() {
    std::string profile;
    getNodeHandle().getParam("profile/side", profile);
    return profile;
  }
  // What arming needs beyond the inputs, found now: the base's link against the launch's, and the working side
  // in force (the handle stage's, the abduction estimator's) against the profile's.
  core::ArmRequest armRequest(const std::string& profile) {
    core::ArmRequest r;
    r.base_link_ok = expected_link_.empty() || base_link_ == expected_link_;
    r.base_link = (base_link_.empty() ? std::string("no base/interface") : base_link_) +
                  (expected_link_.empty() ? " (no ~base_link to check it against)" : " (expected " + expected_link_ + ")");
    const bool vision_seen = in_.vision_time >= 0 && !abduction_side_.empty();
    r.side_ok = !profile.empty() && handle_side_ == profile && (!vision_seen || abduction_side_ == profile);
    r.side = "profile " + (profile.empty() ? std::string("(none)") : profile) + ", handle stage " +
             (handle_side_.empty() ? std::string("(none)") : handle_side_) + ", abduction " +
             (vision_seen ? abduction_side_ : std::string("(none yet)"));
    return r;
  }
  bool arm(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    const std::string profile = profileSide();
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    in_.now = now();
    in_.lateness = 0.0;
    res.success = supervisor_.arm(in_, armRequest(profile), &res.message);
    if (res.success) NODELET_WARN("safety_supervisor: ARMED by the arm service");
    else NODELET_WARN("safety_supervisor: arming refused: %s", res.message.c_str());
    step(ros::Time::now());  // the state says so now
    return true;
  }
  bool disarm(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    const bool was = supervisor_.armed();
    supervisor_.disarm("the disarm service");
    if (was) NODELET_WARN("safety_supervisor: disarmed by the disarm service");
    step(ros::Time::now());  // act now, not at the next period
    res.success = true;
    res.message = was ? "disarmed" : "was not armed";
    return true;
  }
  // Every arming condition, one per line ("PASS|FAIL <name>: <detail>"), without arming: for preflight.
  bool checkArming(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    const std::string profile = profileSide();
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    in_.now = now();
    res.success = true;
    res.message.clear();
    for (const core::ArmCondition& c : supervisor_.armingConditions(in_, armRequest(profile))) {
      res.success = res.success && c.ok;
      res.message += std::string(c.ok ? "PASS " : "FAIL ") + c.name + ": " + c.detail + "\n";
    }
    return true;
  }
  void setEstop(bool on, const char* by) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    if (on != in_.estop) {
      if (on) NODELET_ERROR("safety_supervisor: E-STOP engaged by %s", by);
      else NODELET_WARN("safety_supervisor: e-stop released by %s", by);
    }
    in_.estop = on;
    if (on) step(ros::Time::now());  // act now, not at the next period
  }

  void tick(double lateness) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    const double t = now();
    stall_->onCallback(t);
    countCommanders(std::string());  // a second publisher that connected but has not sent yet
    // commands have stopped for a period: step on every tick, so the base gets zeros at the nominal rate
    if (scheduler_->onTimer(t)) step(ros::Time::now(), std::max(lateness, stall_->since(handle_stall_mark_)));
  }

  // stamp: the time of the data behind the command (the controller's newest sensor sample); lateness: how long
  // this stage did not run since the handle sample arrived (core::SafetyInputs::lateness), 0 for a step on a
  // fresh input
  void step(const ros::Time& stamp, double lateness = 0.0) {
    boost::recursive_mutex::scoped_lock lock(config_mutex_);
    const double t = now();
    in_.now = t;
    in_.lateness = lateness;
    const double dt = scheduler_->step(t);
    core::SafetyOutput out = supervisor_.step(in_, dt);
    if (out.rule == core::SafetyRule::BadCommand && in_.commanders > 1) out.reason = commanders_reason_;
    geometry_msgs::TwistStamped::Ptr cmd(new geometry_msgs::TwistStamped);
    cmd->header.stamp = stamp.isZero() ? ros::Time::now() : stamp;
    cmd->header.frame_id = base_frame_;
    cmd->twist.linear.x = out.linear;
    cmd->twist.angular.z = out.angular;
    cmd_pub_.publish(geometry_msgs::TwistStamped::ConstPtr(cmd));
    if (out.rule != last_rule_) {
      if (out.rule == core::SafetyRule::Ok) NODELET_INFO("safety_supervisor: all clear");
      else NODELET_WARN("safety_supervisor: %s: %s", core::safetyRuleName(out.rule), out.reason.c_str());
    }
    if (!out.latched.empty() && out.latched != last_latched_)
      NODELET_ERROR("safety_supervisor: DISARMED by %s; re-arm with safety/arm", out.latched.c_str());
    const bool changed = out.rule != last_rule_ || out.armed != last_armed_ || out.latched != last_latched_;
    if (changed || ++state_ticks_ % 5 == 0) {
      SafetyState::Ptr s(new SafetyState);
      s->header = cmd->header;
      s->rule = core::safetyRuleName(out.rule);
      s->reason = out.reason;
      s->armed = out.armed;
      s->latched = out.latched;
      s->estop = in_.estop;
      s->degraded = out.degraded;
      s->linear_x = out.linear;
      s->angular_z_dps = out.angular / kDeg;  // the state message is read by people: deg/s
      state_pub_.publish(SafetyState::ConstPtr(s));
    }
    last_rule_ = out.rule;
    last_reason_ = out.reason;
    last_armed_ = out.armed;
    last_latched_ = out.latched;
  }

  std::shared_ptr<CallbackThread> control_;  // first, so it is let go last: the subscriptions and the timer on it go before it
  core::SafetySupervisor supervisor_;
  core::LoadRise load_rise_;
  std::string expected_link_, base_link_, handle_side_, abduction_side_;
  bool last_armed_{false};
  std::string last_latched_;
  core::SafetyParams ceiling_;
  core::SafetyInputs in_;
  bool allow_multiple_commanders_{false};
  std::map<std::string, double> callers_;  // cmd/vel caller id -> last seen [s, watchdog clock]
  std::string commanders_reason_;
  ros::Subscriber cmd_sub_;
  double rate_{50.0};
  std::unique_ptr<core::StepScheduler> scheduler_;
  std::unique_ptr<core::StallClock> stall_;
  double handle_stall_mark_{0};  // the stall total when the last handle sample arrived
  std::string base_frame_;
  core::SafetyRule last_rule_{core::SafetyRule::Ok};
  unsigned long state_ticks_{0};
  boost::recursive_mutex config_mutex_;
  core::ReconfigureGuard<SafetyConfig> guard_{SafetyConfig::__getDefault__()};
  std::shared_ptr<dynamic_reconfigure::Server<SafetyConfig>> server_;
  ros::Publisher cmd_pub_, state_pub_;
  std::vector<ros::Subscriber> subs_;
  ros::ServiceServer engage_srv_, release_srv_, arm_srv_, disarm_srv_, check_srv_;
  WatchdogTimer timer_;
  std::string last_reason_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::SteadyTimer diag_timer_;
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::SafetySupervisorNodelet, nodelet::Nodelet)
