#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "fuzzy_walker/core/ft/handle.h"

using namespace fuzzy_walker::core;

namespace {
HandleModel model(const Eigen::Vector3d& grip, const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
  HandleGeometry g;
  g.rotation = rotation;
  g.grip = grip;
  HandleModel m;
  EXPECT_TRUE(m.configure(g));
  return m;
}
HandleSample sample(HandleModel& m, const Wrench6& w, double t = 0.0) {
  Wrench6 tared;
  HandleSample s;
  EXPECT_TRUE(m.update(w, t, &tared, &s));
  return s;
}
}  // namespace

TEST(Handle, APushAtTheRightGripWithNoWristTorqueHasNoGripTorque) {
  // right grip 0.30 m to the right of the sensor's axis; 16 N forward: the sensor sees r x F = +4.8 N m
  HandleModel m = model({0.0, -0.30, 0.0});
  const double push = 16.0;
  const Eigen::Vector3d r(0.0, -0.30, 0.0), f(push, 0.0, 0.0);
  const Eigen::Vector3d tau = r.cross(f);  // the hand applies no torque of its own
  const HandleSample s = sample(m, {f.x(), f.y(), f.z(), tau.x(), tau.y(), tau.z()});
  EXPECT_NEAR(s.yaw_torque, 0.30 * push, 1e-12);  // counter-clockwise: a one-handed push turns left
  EXPECT_NEAR(s.grip_torque, 0.0, 1e-12);
  EXPECT_NEAR(s.push, push, 1e-12);
}

TEST(Handle, APureWristTwistIsAllGripTorque) {
  HandleModel m = model({0.0, -0.30, 0.05});
  const HandleSample s = sample(m, {0, 0, 0, 0, 0, -2.5});
  EXPECT_NEAR(s.grip_torque, -2.5, 1e-12);
  EXPECT_NEAR(s.yaw_torque, -2.5, 1e-12);
}

TEST(Handle, PushAndTwistTogether) {
  // hand-computed: r = (0.02, 0.30, 0.04) (a left grip), F = (12, 1.5, -20), wrist twist 1.2 N m about z
  HandleModel m = model({0.02, 0.30, 0.04});
  const Eigen::Vector3d r(0.02, 0.30, 0.04), f(12.0, 1.5, -20.0), wrist(0.0, 0.0, 1.2);
  const Eigen::Vector3d tau = wrist + r.cross(f);
  // (r x F)_z = rx Fy - ry Fx = 0.02*1.5 - 0.30*12 = -3.57
  EXPECT_NEAR(r.cross(f).z(), -3.57, 1e-12);
  const HandleSample s = sample(m, {f.x(), f.y(), f.z(), tau.x(), tau.y(), tau.z()});
  EXPECT_NEAR(s.yaw_torque, 1.2 - 3.57, 1e-12);
  EXPECT_NEAR(s.grip_torque, 1.2, 1e-12);
  EXPECT_NEAR(s.vertical_load, 20.0, 1e-12);  // pressing down: leaning on the handle
}

TEST(Handle, AMountRotatedAboutTheVerticalIsReadInTheWalkerFrame) {
  // the sensor turned 90 deg: its +y is the walker's forward
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  HandleModel m = model({0.30, 0.0, 0.0}, rot);  // in the sensor frame, the right grip is at +x
  const Eigen::Vector3d f_walker(10.0, 0.0, 0.0);
  const Eigen::Vector3d f_sensor = rot.transpose() * f_walker;
  const Eigen::Vector3d tau_sensor = Eigen::Vector3d(0.30, 0.0, 0.0).cross(f_sensor);
  const HandleSample s = sample(m, {f_sensor.x(), f_sensor.y(), f_sensor.z(), tau_sensor.x(), tau_sensor.y(), tau_sensor.z()});
  EXPECT_NEAR(s.push, 10.0, 1e-12);
  EXPECT_NEAR(s.yaw_torque, 3.0, 1e-12);
  EXPECT_NEAR(s.grip_torque, 0.0, 1e-12);
}

TEST(Handle, TareAndContactRunOnEverySample) {
  HandleModel m = model({0.0, -0.30, 0.0});
  m.tare().setSamples(10);
  Wrench6 tared;
  HandleSample s;
  for (int k = 0; k < 10; ++k) m.update({1.0, 0, -3.0, 0, 0, 0.2}, 0.001 * k, &tared, &s);  // the handle's weight
  ASSERT_TRUE(m.tare().tare());
  EXPECT_EQ(s.contact, Contact::Released);
  double t = 0.01;
  for (int k = 0; k < 200; ++k, t += 0.001) m.update({17.0, 0, -18.0, 0, 0, 0.2}, t, &tared, &s);
  EXPECT_NEAR(tared[0], 16.0, 1e-12);
  EXPECT_NEAR(s.vertical_load, 15.0, 1e-12);
  EXPECT_EQ(s.contact, Contact::Held);
  EXPECT_NEAR(s.effort, 16.0 + 0.5 * 15.0, 1e-12);
  EXPECT_FALSE(m.update({NAN, 0, 0, 0, 0, 0}, t, &tared, &s));
  EXPECT_EQ(s.contact, Contact::Doubtful);
}

TEST(Handle, RefusesAnUnusableGeometry) {
  HandleGeometry g;
  g.rotation = 2.0 * Eigen::Matrix3d::Identity();
  HandleModel m;
  std::string why;
  EXPECT_FALSE(m.configure(g, &why));
  EXPECT_NE(why.find("rotation"), std::string::npos);
  g = HandleGeometry();
  g.force_sign = 0.5;
  EXPECT_FALSE(m.configure(g, &why));
}
