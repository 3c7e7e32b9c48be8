// rviz markers: the skeleton, the abduction arc and value, the handle wrench, the commanded twist with its
// turn arc, and the controller state. Built and published only while someone subscribes, and its inputs are
// subscribed only then: ft/wrench is itself built only for its subscribers, at the F/T rate (1 kHz and more),
// so an idle viz subscription would cost the walker a message and a callback per F/T sample.
#include <geometry_msgs/TwistStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <pluginlib/class_list_macros.hpp>

#include "fuzzy_walker/Abduction.h"
#include "fuzzy_walker/ControllerState.h"
#include "fuzzy_walker/SafetyState.h"
#include "fuzzy_walker/Skeleton.h"
#include "fuzzy_walker/core/body/body18.h"
#include "fuzzy_walker/core/text_layout.h"

namespace fuzzy_walker {
namespace {
geometry_msgs::Point point(const Eigen::Vector3d& v) {
  geometry_msgs::Point p;
  p.x = v.x();
  p.y = v.y();
  p.z = v.z();
  return p;
}
Eigen::Vector3d vec(const geometry_msgs::Point& p) { return Eigen::Vector3d(p.x, p.y, p.z); }
std_msgs::ColorRGBA color(float r, float g, float b, float a = 1.0f) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}
const char* kSteerNames[5] = {"SharpRight", "GentleRight", "Straight", "GentleLeft", "SharpLeft"};
}  // namespace

class WalkerVizNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("base_frame", base_frame_, "base_link");
    pnh.param("force_scale", force_scale_, 0.01);
    pnh.param("horizon", horizon_, 2.0);
    // the status texts form one column ahead of the walker, left of its centre line, clear of the handle bar
    // and of the user behind it: [x, y, top z] in base_frame [m]
    std::vector<double> column;
    if (pnh.getParam("text_column", column) && column.size() == 3) text_column_ = Eigen::Vector3d(column[0], column[1], column[2]);
    double rate;
    pnh.param("rate", rate, 10.0);
    if (!(rate > 0.0 && rate <= 100.0)) rate = 10.0;
    // the connection callbacks run on this nodelet's queue, like the subscriptions' and the timer's
    pub_ = nh.advertise<visualization_msgs::MarkerArray>(
        "viz/markers", 2, [this](const ros::SingleSubscriberPublisher&) { updateInputs(); },
        [this](const ros::SingleSubscriberPublisher&) { updateInputs(); });
    // stopped until viz/markers has a subscriber: with nobody watching, the nodelet costs no wake-ups
    timer_ = nh.createTimer(ros::Duration(1.0 / rate), &WalkerVizNodelet::tick, this, false, false);
  }

  // Inputs and the timer while viz/markers has a subscriber; none (and nothing kept from before) otherwise.
  void updateInputs() {
    const bool wanted = pub_.getNumSubscribers() > 0;
    if (wanted == !subs_.empty()) return;
    if (!wanted) {
      timer_.stop();
      subs_.clear();
      skeleton_.reset();
      abduction_.reset();
      wrench_.reset();
      cmd_.reset();
      state_.reset();
      safety_.reset();
      return;
    }
    ros::NodeHandle& nh = getNodeHandle();
    subs_.push_back(nh.subscribe<Skeleton>("body/skeleton", 2, [this](const Skeleton::ConstPtr& m) { skeleton_ = m; }));
    subs_.push_back(nh.subscribe<Abduction>("intent/abduction", 2, [this](const Abduction::ConstPtr& m) { abduction_ = m; }));
    subs_.push_back(nh.subscribe<geometry_msgs::WrenchStamped>(
        "ft/wrench", 2, [this](const geometry_msgs::WrenchStamped::ConstPtr& m) { wrench_ = m; }));
    subs_.push_back(nh.subscribe<geometry_msgs::TwistStamped>(
        "cmd/vel", 2, [this](const geometry_msgs::TwistStamped::ConstPtr& m) { cmd_ = m; }));
    subs_.push_back(nh.subscribe<ControllerState>("controller/state", 2,
                                                  [this](const ControllerState::ConstPtr& m) { state_ = m; }));
    subs_.push_back(nh.subscribe<SafetyState>("safety/state", 2, [this](const SafetyState::ConstPtr& m) { safety_ = m; }));
    timer_.start();
  }

  visualization_msgs::Marker marker(const std::string& ns, int type, const std::string& frame) const {
    visualization_msgs::Marker m;
    m.header.frame_id = frame;
    m.header.stamp = ros::Time(0);  // latest transform: the markers describe the present
    m.ns = ns;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = 0.02;
    m.color = color(1, 1, 1);
    m.lifetime = ros::Duration(1.0);  // stale inputs disappear instead of lingering
    return m;
  }

  void tick(const ros::TimerEvent&) {
    if (pub_.getNumSubscribers() == 0) return;
    visualization_msgs::MarkerArray::Ptr out(new visualization_msgs::MarkerArray);
    std::vector<visualization_msgs::Marker> column;  // top to bottom
    addSkeleton(out.get());
    addSafety(&column);
    addCommand(out.get(), &column);
    addWrench(out.get(), &column);
    std::vector<int> lines;
    std::vector<double> heights;
    for (const auto& m : column) {
      lines.push_back(core::lineCount(m.text));
      heights.push_back(m.scale.z);
    }
    const std::vector<double> z = core::stackTextBlocks(text_column_.z(), 0.04, lines, heights);
    for (std::size_t i = 0; i < column.size(); ++i) {
      column[i].pose.position.x = text_column_.x();
      column[i].pose.position.y = text_column_.y();
      column[i].pose.position.z = z[i];
      out->markers.push_back(column[i]);
    }
    pub_.publish(visualization_msgs::MarkerArray::ConstPtr(out));
  }

  void addSkeleton(visualization_msgs::MarkerArray* out) const {
    if (!skeleton_) return;
    const auto& k = skeleton_->keypoints;
    visualization_msgs::Marker bones = marker("skeleton_bones", visualization_msgs::Marker::LINE_LIST, skeleton_->header.frame_id);
    bones.color = color(0.2f, 0.8f, 1.0f);
    for (const auto& b : core::kBody18Bones)
      if (k[b.first].valid && k[b.second].valid) {
        bones.points.push_back(k[b.first].position);
        bones.points.push_back(k[b.second].position);
      }
    visualization_msgs::Marker joints = marker("skeleton_joints", visualization_msgs::Marker::SPHERE_LIST, skeleton_->header.frame_id);
    joints.scale.x = joints.scale.y = joints.scale.z = 0.05;
    joints.color = color(1.0f, 0.9f, 0.2f);
    for (const auto& j : k)
      if (j.valid) joints.points.push_back(j.position);
    out->markers.push_back(bones);
    out->markers.push_back(joints);

    if (!abduction_) return;
    const bool right = abduction_->side == "right";
    const int s = right ? core::RIGHT_SHOULDER : core::LEFT_SHOULDER;
    const int e = right ? core::RIGHT_ELBOW : core::LEFT_ELBOW;
    const int h = right ? core::RIGHT_HIP : core::LEFT_HIP;
    visualization_msgs::Marker text = marker("abduction_text", visualization_msgs::Marker::TEXT_VIEW_FACING, skeleton_->header.frame_id);
    text.scale.z = 0.06;
    if (!(k[s].valid && k[e].valid && k[h].valid) || !abduction_->valid) {
      if (k[s].valid) {
        text.pose.position = point(vec(k[s].position) + Eigen::Vector3d(0, right ? -kAbductionTextOut : kAbductionTextOut, 0));
        text.color = color(1, 0.3f, 0.3f);
        text.text = "abduction invalid";
        out->markers.push_back(text);
      }
      return;
    }
    const Eigen::Vector3d o = vec(k[s].position);
    const Eigen::Vector3d to_hip = (vec(k[h].position) - o).normalized(), to_elbow = (vec(k[e].position) - o).normalized();
    const Eigen::Quaterniond full = Eigen::Quaterniond::FromTwoVectors(to_hip, to_elbow);
    visualization_msgs::Marker arc = marker("abduction_arc", visualization_msgs::Marker::LINE_STRIP, skeleton_->header.frame_id);
    arc.color = color(1.0f, 0.5f, 0.0f);
    for (int i = 0; i <= 20; ++i)
      arc.points.push_back(point(o + 0.15 * (Eigen::Quaterniond::Identity().slerp(i / 20.0, full) * to_hip)));
    out->markers.push_back(arc);
    char buf[64];
    std::snprintf(buf, sizeof(buf), "abduction %.1f deg\n(raw %.1f)", abduction_->angle_deg, abduction_->angle_raw_deg);
    text.text = buf;
    // outwards of the working shoulder (the head is above it, the arm below): nothing else is drawn there
    text.pose.position = point(o + Eigen::Vector3d(0, right ? -kAbductionTextOut : kAbductionTextOut, 0.05));
    text.color = color(1.0f, 0.6f, 0.1f);
    out->markers.push_back(text);
  }

  void addWrench(visualization_msgs::MarkerArray* out, std::vector<visualization_msgs::Marker>* column) const {
    if (!wrench_) return;
    visualization_msgs::Marker arrow = marker("wrench_force", visualization_msgs::Marker::ARROW, wrench_->header.frame_id);
    arrow.scale.x = 0.02;
    arrow.scale.y = 0.04;
    arrow.scale.z = 0.05;
    arrow.color = color(1.0f, 0.2f, 0.8f);
    const Eigen::Vector3d f(wrench_->wrench.force.x, wrench_->wrench.force.y, wrench_->wrench.force.z);
    arrow.points.push_back(point(Eigen::Vector3d::Zero()));
    arrow.points.push_back(point(force_scale_ * f));
    out->markers.push_back(arrow);
    visualization_msgs::Marker text = marker("wrench_text", visualization_msgs::Marker::TEXT_VIEW_FACING, base_frame_);
    text.scale.z = 0.055;
    text.color = arrow.color;
    char buf[96];
    std::snprintf(buf, sizeof(buf), "handle F %.1f %.1f %.1f N\nT %.2f %.2f %.2f N m", f.x(), f.y(), f.z(),
                  wrench_->wrench.torque.x, wrench_->wrench.torque.y, wrench_->wrench.torque.z);
    text.text = buf;
    column->push_back(text);
  }

  void addCommand(visualization_msgs::MarkerArray* out, std::vector<visualization_msgs::Marker>* column) const {
    if (!cmd_) return;
    const double v = cmd_->twist.linear.x, w = cmd_->twist.angular.z;
    visualization_msgs::Marker arrow = marker("cmd_arrow", visualization_msgs::Marker::ARROW, base_frame_);
    arrow.scale.x = 0.04;
    arrow.scale.y = 0.08;
    arrow.scale.z = 0.1;
    arrow.color = color(0.1f, 1.0f, 0.2f);
    arrow.points.push_back(point(Eigen::Vector3d(0, 0, 0.05)));
    arrow.points.push_back(point(Eigen::Vector3d(v, 0, 0.05)));
    out->markers.push_back(arrow);
    // where the command would take the walker over the horizon: a unicycle arc
    visualization_msgs::Marker arc = marker("cmd_turn_arc", visualization_msgs::Marker::LINE_STRIP, base_frame_);
    arc.color = color(0.1f, 1.0f, 0.2f, 0.8f);
    double x = 0, y = 0, th = 0;
    const int n = 40;
    const double dt = horizon_ / n;
    arc.points.push_back(point(Eigen::Vector3d(0, 0, 0.02)));
    for (int i = 0; i < n; ++i) {
      x += v * std::cos(th) * dt;
      y += v * std::sin(th) * dt;
      th += w * dt;
      arc.points.push_back(point(Eigen::Vector3d(x, y, 0.02)));
    }
    out->markers.push_back(arc);

    visualization_msgs::Marker text = marker("controller_state", visualization_msgs::Marker::TEXT_VIEW_FACING, base_frame_);
    text.scale.z = 0.055;
    text.color = color(1, 1, 1);
    char buf[384];
    if (state_) {
      // the three strongest rules, as "angle x torque -> term strength"
      static const char* kAngle[3] = {"Low", "Middle", "High"};
      static const char* kTorque[3] = {"Neg", "Neu", "Pos"};
      int order[9] = {0, 1, 2, 3, 4, 5, 6, 7, 8};
      std::sort(order, order + 9, [this](int a, int b) { return state_->rule_activation[a] > state_->rule_activation[b]; });
      std::string rules;
      for (int i = 0; i < 3 && state_->controller == "fuzzy"; ++i) {
        char r[48];
        std::snprintf(r, sizeof(r), "%s%s x %s %.2f", i ? ", " : "\nrules: ", kAngle[order[i] / 3], kTorque[order[i] % 3],
                      state_->rule_activation[order[i]]);
        rules += r;
      }
      if (state_->controller == "fuzzy" && state_->adaptation) {  // where the adaptation has moved the terms
        char r[96];
        std::snprintf(r, sizeof(r), "\nadaptation: Middle %.1f deg (%+.1f)%s", state_->middle_centre_deg,
                      state_->middle_offset_deg, state_->adapting ? " learning" : "");
        rules += r;
      }
      int best = 2;
      for (int k = 0; k < 5; ++k)
        if (state_->steer_strength[k] > state_->steer_strength[best]) best = k;
      std::snprintf(buf, sizeof(buf), "%s: v %.2f m/s  w %.1f deg/s\ntorque %.2f N m  angle %.1f deg\nstrongest %s (%.2f)%s%s%s",
                    state_->controller.c_str(), v, w * 180.0 / M_PI, state_->yaw_torque, state_->angle_deg,
                    kSteerNames[best], state_->steer_strength[best], rules.c_str(), state_->note.empty() ? "" : "\n",
                    state_->note.c_str());
    } else {
      std::snprintf(buf, sizeof(buf), "v %.2f m/s  w %.1f deg/s", v, w * 180.0 / M_PI);
    }
    text.text = buf;
    column->push_back(text);
  }

  void addSafety(std::vector<visualization_msgs::Marker>* column) const {
    if (!safety_) return;
    visualization_msgs::Marker text = marker("safety_state", visualization_msgs::Marker::TEXT_VIEW_FACING, base_frame_);
    text.scale.z = 0.07;
    const bool ok = safety_->rule == "ok";
    text.color = ok ? color(0.3f, 1.0f, 0.3f) : (safety_->degraded ? color(1.0f, 0.8f, 0.1f) : color(1.0f, 0.2f, 0.2f));
    text.text = ok ? "safety: ok" : "safety: " + safety_->rule + " - " + safety_->reason;
    column->push_back(text);
  }

  static constexpr double kAbductionTextOut = 0.45;  // [m] sideways from the working shoulder
  std::string base_frame_;
  double force_scale_{0.01}, horizon_{2.0};
  Eigen::Vector3d text_column_{0.55, 0.35, 1.95};
  Skeleton::ConstPtr skeleton_;
  Abduction::ConstPtr abduction_;
  geometry_msgs::WrenchStamped::ConstPtr wrench_;
  geometry_msgs::TwistStamped::ConstPtr cmd_;
  ControllerState::ConstPtr state_;
  SafetyState::ConstPtr safety_;
  ros::Publisher pub_;
  std::vector<ros::Subscriber> subs_;
  ros::Timer timer_;
};

}  // namespace fuzzy_walker

PLUGINLIB_EXPORT_CLASS(fuzzy_walker::WalkerVizNodelet, nodelet::Nodelet)
