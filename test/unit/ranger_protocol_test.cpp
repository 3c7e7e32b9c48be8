#include <gtest/gtest.h>

#include <cmath>

#include "fuzzy_walker/core/base/ranger_protocol.h"
#include "can_frame_helpers.h"

using namespace fuzzy_walker::core;
using fuzzy_walker::io::CanFrame;

namespace {
std::array<uint8_t, 8> bytes(std::initializer_list<uint8_t> b) {
  std::array<uint8_t, 8> a{};
  int i = 0;
  for (uint8_t x : b) a[i++] = x;
  return a;
}
}  // namespace

TEST(RangerProtocol, MotionCommandVectors) {
  CanFrame f;
  // AgileX sheet example: 0.15 m/s -> 00 96, 0.2 rad inner angle -> 00 C8 in bytes 6-7
  ASSERT_TRUE(encodeMotionCommand(MotionCommand{0.15, 0.0, 0.0, 0.2}, &f));
  EXPECT_EQ(f.id, 0x111u);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_EQ(f.data, bytes({0x00, 0x96, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC8}));
  // negative values, two's complement big-endian
  ASSERT_TRUE(encodeMotionCommand(MotionCommand{-0.15, -1.0, 0.0, -0.2}, &f));
  EXPECT_EQ(f.data, bytes({0xFF, 0x6A, 0xFC, 0x18, 0x00, 0x00, 0xFF, 0x38}));
  // rounded, not truncated: 0.0999 m/s is 100 mm/s (a C cast would send 99)
  ASSERT_TRUE(encodeMotionCommand(MotionCommand{0.0999, 0.0005, -0.0004, 0.0}, &f));
  EXPECT_EQ(f.data, bytes({0x00, 0x64, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00}));
  // saturated to int16
  ASSERT_TRUE(encodeMotionCommand(MotionCommand{40.0, -40.0, 1e9, -1e9}, &f));
  EXPECT_EQ(f.data, bytes({0x7F, 0xFF, 0x80, 0x00, 0x7F, 0xFF, 0x80, 0x00}));
}

TEST(RangerProtocol, NonFiniteCommandIsRefused) {
  CanFrame f = frame(0x123, {1, 2, 3});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(encodeMotionCommand(MotionCommand{nan, 0, 0, 0}, &f));
  EXPECT_FALSE(encodeMotionCommand(MotionCommand{0, std::numeric_limits<double>::infinity(), 0, 0}, &f));
  EXPECT_FALSE(encodeMotionCommand(MotionCommand{0, 0, nan, 0}, &f));
  EXPECT_FALSE(encodeMotionCommand(MotionCommand{0, 0, 0, -nan}, &f));
  EXPECT_EQ(f.id, 0x123u);  // untouched
}

TEST(RangerProtocol, ModeFrames) {
  CanFrame f = encodeControlMode(ranger::CONTROL_CAN);
  EXPECT_EQ(f.id, 0x421u);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_EQ(f.data, bytes({0x01}));
  EXPECT_EQ(encodeControlMode(ranger::CONTROL_CAN, 1).dlc, 1);
  f = encodeMotionMode(ranger::MODE_SPIN);
  EXPECT_EQ(f.id, 0x141u);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_EQ(f.data, bytes({0x02}));
}

TEST(RangerProtocol, DecodeSystemStateAndMotion) {
  RangerFeedback fb;
  ASSERT_EQ(decodeFeedback(frame(0x211, {0x00, 0x01, 0x00, 0xF0, 0x00, 0x05, 0x00, 0x2A}), &fb), DecodeResult::SystemState);
  EXPECT_EQ(fb.system.vehicle_state, ranger::VEHICLE_NORMAL);
  EXPECT_EQ(fb.system.control_mode, ranger::CONTROL_CAN);
  EXPECT_DOUBLE_EQ(fb.system.battery_voltage, 24.0);
  EXPECT_EQ(fb.system.error_code, 5);
  EXPECT_EQ(fb.system.count, 42);
  ASSERT_EQ(decodeFeedback(frame(0x221, {0x01, 0x2C, 0xFE, 0x0C, 0x00, 0x00, 0xFF, 0x38}), &fb), DecodeResult::MotionState);
  EXPECT_DOUBLE_EQ(fb.motion.linear, 0.3);
  EXPECT_DOUBLE_EQ(fb.motion.angular, -0.5);
  EXPECT_DOUBLE_EQ(fb.motion.steering, -0.2);
  ASSERT_EQ(decodeFeedback(frame(0x291, {0x02, 0x01}), &fb), DecodeResult::ModeState);
  EXPECT_EQ(fb.mode.motion_mode, ranger::MODE_SPIN);
  EXPECT_TRUE(fb.mode.changing);
}

TEST(RangerProtocol, DecodeActuatorsAnglesSpeedsBms) {
  RangerFeedback fb;
  ASSERT_EQ(decodeFeedback(frame(0x253, {0x05, 0xDC, 0xFF, 0xEC, 0x00, 0x01, 0x86, 0xA0}), &fb), DecodeResult::ActuatorHighSpeed);
  EXPECT_EQ(fb.actuator_hs[2].rpm, 1500);
  EXPECT_DOUBLE_EQ(fb.actuator_hs[2].current, -2.0);
  EXPECT_EQ(fb.actuator_hs[2].pulse_count, 100000);
  ASSERT_EQ(decodeFeedback(frame(0x268, {0x00, 0xF0, 0x00, 0x23, 0xE2, 0x21, 0, 0}), &fb), DecodeResult::ActuatorLowSpeed);
  EXPECT_DOUBLE_EQ(fb.actuator_ls[7].driver_voltage, 24.0);
  EXPECT_EQ(fb.actuator_ls[7].driver_temp, 35);
  EXPECT_EQ(fb.actuator_ls[7].motor_temp, -30);
  EXPECT_EQ(fb.actuator_ls[7].driver_state, 0x21);
  ASSERT_EQ(decodeFeedback(frame(0x271, {0x01, 0xF4, 0xFE, 0x0C, 0x00, 0x00, 0x02, 0xBA}), &fb), DecodeResult::SteeringAngles);
  EXPECT_DOUBLE_EQ(fb.steering_angles[0], 0.5);
  EXPECT_DOUBLE_EQ(fb.steering_angles[1], -0.5);
  EXPECT_DOUBLE_EQ(fb.steering_angles[3], 0.698);
  ASSERT_EQ(decodeFeedback(frame(0x281, {0x01, 0x2C, 0x01, 0x2C, 0x01, 0x2C, 0x01, 0x2C}), &fb), DecodeResult::WheelSpeeds);
  EXPECT_DOUBLE_EQ(fb.wheel_speeds[2], 0.3);
  ASSERT_EQ(decodeFeedback(frame(0x361, {87, 100, 0x00, 0xFC, 0xFF, 0xF1, 0x01, 0x31}), &fb), DecodeResult::Bms);
  EXPECT_EQ(fb.bms.soc, 87);
  EXPECT_EQ(fb.bms.soh, 100);
  EXPECT_DOUBLE_EQ(fb.bms.voltage, 25.2);
  EXPECT_DOUBLE_EQ(fb.bms.current, -1.5);
  EXPECT_DOUBLE_EQ(fb.bms.temperature, 30.5);
}

TEST(RangerProtocol, UnknownIdsAndWrongLengthsLeaveStateAlone) {
  RangerFeedback fb;
  decodeFeedback(frame(0x211, {0, 1, 0, 240, 0, 0, 0, 0}), &fb);
  EXPECT_EQ(decodeFeedback(frame(0x231, {1, 2, 3, 4, 5, 6, 7, 8}), &fb), DecodeResult::UnknownId);
  EXPECT_EQ(decodeFeedback(frame(0x250, {1, 2, 3, 4, 5, 6, 7, 8}), &fb), DecodeResult::UnknownId);
  EXPECT_EQ(decodeFeedback(frame(0x259, {1, 2, 3, 4, 5, 6, 7, 8}), &fb), DecodeResult::UnknownId);
  EXPECT_EQ(decodeFeedback(frame(0x211, {2, 3, 0, 0, 0, 0, 0}), &fb), DecodeResult::BadDlc);
  EXPECT_EQ(decodeFeedback(frame(0x291, {2}), &fb), DecodeResult::BadDlc);
  EXPECT_EQ(decodeFeedback(frame(0x361, {}), &fb), DecodeResult::BadDlc);
  EXPECT_EQ(fb.system.vehicle_state, 0);
  EXPECT_EQ(fb.system.control_mode, 1);
}
