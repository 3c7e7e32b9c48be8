#include "fuzzy_walker/core/base/ranger_protocol.h"

#include <cmath>
#include <limits>

namespace fuzzy_walker {
namespace core {
namespace {

int16_t milli(double x) {  // x in SI units -> int16 count of 0.001 units, rounded, saturated
  const double c = std::round(x * 1000.0);
  if (c >= std::numeric_limits<int16_t>::max()) return std::numeric_limits<int16_t>::max();
  if (c <= std::numeric_limits<int16_t>::min()) return std::numeric_limits<int16_t>::min();
  return static_cast<int16_t>(c);
}

void put16(uint8_t* p, int16_t v) {
  const uint16_t u = static_cast<uint16_t>(v);
  p[0] = static_cast<uint8_t>(u >> 8);
  p[1] = static_cast<uint8_t>(u & 0xff);
}
int16_t s16(const uint8_t* p) { return static_cast<int16_t>(static_cast<uint16_t>(p[0] << 8 | p[1])); }
uint16_t u16(const uint8_t* p) { return static_cast<uint16_t>(p[0] << 8 | p[1]); }
int32_t s32(const uint8_t* p) {
  return static_cast<int32_t>(static_cast<uint32_t>(p[0]) << 24 | static_cast<uint32_t>(p[1]) << 16 |
                              static_cast<uint32_t>(p[2]) << 8 | p[3]);
}

io::CanFrame frame8(uint32_t id) {
  io::CanFrame f;
  f.id = id;
  f.dlc = 8;
  return f;
}

}  // namespace

bool encodeMotionCommand(const MotionCommand& c, io::CanFrame* f) {
  if (!std::isfinite(c.linear) || !std::isfinite(c.angular) || !std::isfinite(c.lateral) || !std::isfinite(c.steering))
    return false;
  *f = frame8(ranger::kMotionCommand);
  put16(&f->data[0], milli(c.linear));
  put16(&f->data[2], milli(c.angular));
  put16(&f->data[4], milli(c.lateral));
  put16(&f->data[6], milli(c.steering));
  return true;
}

io::CanFrame encodeControlMode(uint8_t mode, uint8_t dlc) {
  io::CanFrame f = frame8(ranger::kControlModeCommand);
  f.dlc = dlc == 1 ? 1 : 8;
  f.data[0] = mode;
  return f;
}

io::CanFrame encodeMotionMode(uint8_t mode) {
  io::CanFrame f = frame8(ranger::kMotionModeCommand);
  f.data[0] = mode;
  return f;
}

DecodeResult decodeFeedback(const io::CanFrame& f, RangerFeedback* fb) {
  const uint8_t* d = f.data.data();
  auto need = [&](int n, DecodeResult ok) { return f.dlc == n ? ok : DecodeResult::BadDlc; };
  if (f.id == ranger::kSystemState) {
    if (f.dlc != 8) return DecodeResult::BadDlc;
    fb->system.vehicle_state = d[0];
    fb->system.control_mode = d[1];
    fb->system.battery_voltage = 0.1 * s16(d + 2);
    fb->system.error_code = u16(d + 4);
    fb->system.count = d[7];
    return DecodeResult::SystemState;
  }
  if (f.id == ranger::kMotionState) {
    if (f.dlc != 8) return DecodeResult::BadDlc;
    fb->motion.linear = 0.001 * s16(d);
    fb->motion.angular = 0.001 * s16(d + 2);
    fb->motion.lateral = 0.001 * s16(d + 4);
    fb->motion.steering = 0.001 * s16(d + 6);
    return DecodeResult::MotionState;
  }
  if (f.id == ranger::kMotionModeState) {  // the SDK sends 2 bytes; tolerate padding to 8
    if (f.dlc < 2 || f.dlc > 8) return DecodeResult::BadDlc;
    fb->mode.motion_mode = d[0];
    fb->mode.changing = d[1] != 0;
    return DecodeResult::ModeState;
  }
  if (f.id >= ranger::kActuatorHighSpeed && f.id < ranger::kActuatorHighSpeed + 8) {
    if (f.dlc != 8) return DecodeResult::BadDlc;
    ActuatorHighSpeed& a = fb->actuator_hs[f.id - ranger::kActuatorHighSpeed];
    a.rpm = s16(d);
    a.current = 0.1 * s16(d + 2);
    a.pulse_count = s32(d + 4);
    return DecodeResult::ActuatorHighSpeed;
  }
  if (f.id >= ranger::kActuatorLowSpeed && f.id < ranger::kActuatorLowSpeed + 8) {
    if (f.dlc != 8) return DecodeResult::BadDlc;
    ActuatorLowSpeed& a = fb->actuator_ls[f.id - ranger::kActuatorLowSpeed];
    a.driver_voltage = 0.1 * u16(d);
    a.driver_temp = s16(d + 2);
    a.motor_temp = static_cast<int8_t>(d[4]);
    a.driver_state = d[5];
    return DecodeResult::ActuatorLowSpeed;
  }
  if (f.id == ranger::kSteeringAngles || f.id == ranger::kWheelSpeeds) {
    const DecodeResult r = need(8, f.id == ranger::kSteeringAngles ? DecodeResult::SteeringAngles : DecodeResult::WheelSpeeds);
    if (r == DecodeResult::BadDlc) return r;
    std::array<double, 4>& out = f.id == ranger::kSteeringAngles ? fb->steering_angles : fb->wheel_speeds;
    for (int i = 0; i < 4; ++i) out[i] = 0.001 * s16(d + 2 * i);
    return r;
  }
  if (f.id == ranger::kBms) {
    if (f.dlc != 8) return DecodeResult::BadDlc;
    fb->bms.soc = d[0];
    fb->bms.soh = d[1];
    fb->bms.voltage = 0.1 * s16(d + 2);
    fb->bms.current = 0.1 * s16(d + 4);
    fb->bms.temperature = 0.1 * s16(d + 6);
    return DecodeResult::Bms;
  }
  return DecodeResult::UnknownId;
}

}  // namespace core
}  // namespace fuzzy_walker
