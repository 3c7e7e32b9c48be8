#include "fuzzy_walker/io/ranger_driver.h"

#include <cmath>

namespace fuzzy_walker {
namespace io {

using namespace core;

RangerDriver::RangerDriver(CanBus& bus, const RangerDriverConfig& config) : bus_(bus), config_(config) {}

void RangerDriver::setCommand(double v, double omega, double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  cmd_time_ = now;
  cmd_valid_ = std::isfinite(v) && std::isfinite(omega);
  if (!cmd_valid_) {
    ++st_.rejected_commands;
    cmd_v_ = cmd_w_ = 0.0;
  } else {
    cmd_v_ = v;
    cmd_w_ = omega;
  }
  const bool ends_motion = last_sent_moving_ && cmd_v_ == 0.0 && cmd_w_ == 0.0;
  const bool ends_turn = last_sent_turning_ && cmd_w_ == 0.0;
  if (!ends_motion && !ends_turn) return;
  AckermannCommand cmd;  // zero; straight ahead at the commanded speed if only the turn ended
  if (!ends_motion && inhibited_.empty() && blocked_.empty() && now >= hold_until_) {
    cmd = toDoubleAckermann(cmd_v_, 0.0, config_.geometry, config_.spot_turn, config_.spin_bytes);
    if (!modeOk(cmd.mode)) cmd = AckermannCommand();
  }
  sendMotion(cmd);
  ++st_.immediate_stops;
}

bool RangerDriver::modeOk(uint8_t mode) const {
  return mode_known_ ? st_.feedback.mode.motion_mode == mode && !st_.feedback.mode.changing
                     : !config_.require_mode_feedback && mode == ranger::MODE_DUAL_ACKERMANN;
}

void RangerDriver::sendMotion(const AckermannCommand& cmd) {
  CanFrame f;
  encodeMotionCommand(cmd.frame, &f);  // finite by construction
  if (bus_.send(f)) {
    ++st_.frames_sent;
    last_sent_turning_ = cmd.frame.angular != 0.0 || cmd.frame.steering != 0.0;
    last_sent_moving_ = last_sent_turning_ || cmd.frame.linear != 0.0 || cmd.frame.lateral != 0.0;
  } else {
    ++st_.send_failures;
  }
}

bool RangerDriver::stopped() const {
  return std::fabs(st_.feedback.motion.linear) < 0.01 && std::fabs(st_.feedback.motion.angular) < 0.01 &&
         std::fabs(st_.feedback.motion.lateral) < 0.01;
}

void RangerDriver::tick(double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool system_fresh = now - last_system_ <= config_.feedback_timeout;
  const bool can_mode = system_fresh && st_.feedback.system.control_mode == ranger::CONTROL_CAN;
  // At power-up and after a reboot the base is in standby and ignores 0x111: ask for CAN mode. Not after its
  // remote took over: handing control back to this program is the operator's act (enableCanMode()), and the
  // walker is disarmed meanwhile (base_fault latches).
  if (!can_mode && !remote_latched_ && now - last_reenable_ >= config_.reenable_period) {
    if (bus_.send(encodeControlMode(ranger::CONTROL_CAN, config_.enable_dlc))) ++st_.reenables_sent;
    last_reenable_ = now;
  }

  AckermannCommand cmd;  // zero unless a fresh, valid command says otherwise
  const bool fresh = now - cmd_time_ <= config_.cmd_timeout;
  if (fresh && cmd_valid_ && inhibited_.empty() && blocked_.empty() && now >= hold_until_) {
    cmd = toDoubleAckermann(cmd_v_, cmd_w_, config_.geometry, config_.spot_turn, config_.spin_bytes);
    if (cmd.held) ++st_.held_spot_turns;
    if (cmd.turn_limited) ++st_.limited_turns;
  } else if (!fresh && cmd_time_ > -1e8) {
    ++st_.zero_frames_timeout;
  }
  // Change the motion mode only at rest; until the base confirms it, command zero.
  if (!modeOk(cmd.mode)) {
    const uint8_t wanted = cmd.mode;
    if (stopped() && now - last_mode_cmd_ >= config_.reenable_period) {
      bus_.send(encodeMotionMode(wanted));
      last_mode_cmd_ = now;
    }
    cmd = AckermannCommand();
  }
  sendMotion(cmd);
}

void RangerDriver::onFrame(const CanFrame& frame, double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++st_.frames_received;
  switch (decodeFeedback(frame, &st_.feedback)) {
    case DecodeResult::UnknownId:
      ++st_.unknown_ids;
      return;
    case DecodeResult::BadDlc:
      ++st_.bad_dlc;
      return;
    case DecodeResult::SystemState: {
      last_system_ = now;
      const uint8_t mode = st_.feedback.system.control_mode;
      const bool can_mode = mode == ranger::CONTROL_CAN;
      if (was_can_mode_ && !can_mode) {
        ++st_.fell_out_of_can_mode;
        last_reenable_ = -1e9;  // a reboot (standby): re-enable at the next tick
      }
      // the remote (or another controller on the UART) has the base: it keeps it until an operator hands it back
      if (mode == ranger::CONTROL_RC || mode == ranger::CONTROL_UART) remote_latched_ = true;
      was_can_mode_ = can_mode;
      return;
    }
    case DecodeResult::ModeState:
      mode_known_ = true;
      return;
    default:
      return;
  }
}

void RangerDriver::inhibit(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  inhibited_ = reason.empty() ? "motion inhibited" : reason;
}

void RangerDriver::holdUntil(double until) {
  std::lock_guard<std::mutex> lock(mutex_);
  hold_until_ = until;
}

void RangerDriver::onBusError(double now, uint32_t detail) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++st_.bus_errors;
  last_bus_error_ = now;
  st_.bus_off = (detail & kCanErrorBusOff) != 0;
}

bool RangerDriver::enableCanMode(std::string* why) {
  std::lock_guard<std::mutex> lock(mutex_);
  const uint8_t mode = st_.feedback.system.control_mode;
  if (mode == ranger::CONTROL_RC || mode == ranger::CONTROL_UART) {
    if (why) *why = "the remote still has the base (control mode " + std::to_string(mode) +
                    "): switch its SWB to command mode or switch it off, then ask again";
    return false;
  }
  remote_latched_ = false;
  last_reenable_ = -1e9;  // at the next tick
  return true;
}

void RangerDriver::block(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  blocked_ = reason.empty() ? "motion blocked" : reason;
}

void RangerDriver::unblock() {
  std::lock_guard<std::mutex> lock(mutex_);
  blocked_.clear();
}

RangerStatus RangerDriver::status(double now) const {
  std::lock_guard<std::mutex> lock(mutex_);
  RangerStatus s = st_;
  s.link_open = bus_.isOpen();
  s.feedback_fresh = now - last_system_ <= config_.feedback_timeout;
  s.in_can_mode = s.feedback_fresh && s.feedback.system.control_mode == ranger::CONTROL_CAN;
  s.remote_took_over = remote_latched_;
  if (!inhibited_.empty()) s.reason = inhibited_;
  else if (!blocked_.empty()) s.reason = blocked_;
  else if (!s.link_open) s.reason = "CAN link down";
  else if (now - last_bus_error_ < config_.bus_error_hold)
    s.reason = st_.bus_off ? "CAN bus-off (the interface restarts after its restart-ms, doc/can.md)" : "CAN bus error";
  else if (!s.feedback_fresh) s.reason = "no system state from the base";
  else if (s.feedback.system.vehicle_state != ranger::VEHICLE_NORMAL)
    s.reason = s.feedback.system.vehicle_state == ranger::VEHICLE_ESTOP ? "base e-stop" : "base exception";
  else if (!s.in_can_mode)
    s.reason = s.feedback.system.control_mode == ranger::CONTROL_RC ? "remote control active"
               : remote_latched_ ? "the remote took over: once it hands back, re-enable CAN mode (base/enable_can_mode)"
                                 : "base not in CAN mode";
  else if (s.feedback.system.error_code != 0) s.reason = "base error code";
  s.healthy = s.reason.empty();
  return s;
}

}  // namespace io
}  // namespace fuzzy_walker
