#pragma once
// AgileX Ranger Mini V3 CAN protocol ("protocol V2"): 500 kbit/s, standard ids, big-endian, no checksum.
// Layouts from the public ugv_sdk / ranger_ros sources and AgileX sheets (see README, "CAN base output").
#include <array>
#include <cstdint>

#include "fuzzy_walker/io/can_frame.h"

namespace fuzzy_walker {
namespace core {

namespace ranger {
constexpr uint32_t kMotionCommand = 0x111;
constexpr uint32_t kMotionModeCommand = 0x141;
constexpr uint32_t kControlModeCommand = 0x421;
constexpr uint32_t kSystemState = 0x211;
constexpr uint32_t kMotionState = 0x221;
constexpr uint32_t kActuatorHighSpeed = 0x251;  // ..0x258, motor 1..8
constexpr uint32_t kActuatorLowSpeed = 0x261;   // ..0x268
constexpr uint32_t kSteeringAngles = 0x271;
constexpr uint32_t kWheelSpeeds = 0x281;
constexpr uint32_t kMotionModeState = 0x291;
constexpr uint32_t kBms = 0x361;

enum VehicleState : uint8_t { VEHICLE_NORMAL = 0, VEHICLE_ESTOP = 1, VEHICLE_EXCEPTION = 2 };
enum ControlMode : uint8_t { CONTROL_STANDBY = 0, CONTROL_CAN = 1, CONTROL_UART = 2, CONTROL_RC = 3 };
enum MotionMode : uint8_t { MODE_DUAL_ACKERMANN = 0, MODE_PARALLEL = 1, MODE_SPIN = 2, MODE_PARK = 3, MODE_SIDE_SLIP = 4 };
}  // namespace ranger

/// 0x111 fields in SI units: m/s, rad/s, m/s, rad (inner-wheel steering angle, positive = left when forward).
struct MotionCommand {
  double linear{0.0}, angular{0.0}, lateral{0.0}, steering{0.0};
};

/// Round to the nearest 0.001 unit and saturate to int16. False (frame untouched) if any field is NaN or Inf.
bool encodeMotionCommand(const MotionCommand& cmd, io::CanFrame* frame);
/// 0x421 {mode}; dlc 8 as the SDK sends (bytes 1-7 zero) or 1 as the Hunter sheet lists.
io::CanFrame encodeControlMode(uint8_t mode, uint8_t dlc = 8);
/// 0x141 {mode}, dlc 8.
io::CanFrame encodeMotionMode(uint8_t mode);

struct SystemState {
  uint8_t vehicle_state{0}, control_mode{0};
  double battery_voltage{0.0};  // [V]
  uint16_t error_code{0};
  uint8_t count{0};
};
struct MotionState : MotionCommand {};
struct ModeState {
  uint8_t motion_mode{0};
  bool changing{false};
};
struct ActuatorHighSpeed {
  int16_t rpm{0};
  double current{0.0};  // [A]
  int32_t pulse_count{0};
};
struct ActuatorLowSpeed {
  double driver_voltage{0.0};  // [V]
  int16_t driver_temp{0};      // [deg C]
  int8_t motor_temp{0};        // [deg C]
  uint8_t driver_state{0};     // bits: 0x01 low input voltage, 0x02 motor overheat, 0x04 overload, 0x08 driver
                               // overheat, 0x10 sensor fault, 0x20 driver fault, 0x40 enabled (SDK name), 0x80 reset
};
struct Bms {
  uint8_t soc{0}, soh{0};
  double voltage{0.0}, current{0.0}, temperature{0.0};  // [V], [A], [deg C]
};

enum class DecodeResult { SystemState, MotionState, ModeState, ActuatorHighSpeed, ActuatorLowSpeed, SteeringAngles,
                          WheelSpeeds, Bms, UnknownId, BadDlc };

/// Everything the base reports, as last decoded.
struct RangerFeedback {
  SystemState system;
  MotionState motion;
  ModeState mode;
  std::array<ActuatorHighSpeed, 8> actuator_hs{};
  std::array<ActuatorLowSpeed, 8> actuator_ls{};
  std::array<double, 4> steering_angles{};  // [rad], motors 5..8
  std::array<double, 4> wheel_speeds{};     // [m/s], motors 1..4
  Bms bms;
};

/// Decodes one base->host frame into *fb (only the fields of that frame change). Unknown ids and frames with a
/// length other than the layout's are reported and leave *fb untouched. Any byte content is valid.
DecodeResult decodeFeedback(const io::CanFrame& frame, RangerFeedback* fb);

}  // namespace core
}  // namespace fuzzy_walker
