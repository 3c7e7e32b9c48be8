#pragma once
// The Ranger Mini V3 base link, ROS-free: a 50 Hz send step with its own command watchdog, CAN-mode
// re-enable, motion-mode handling, and feedback decoding with health. Times are seconds on any monotonic clock.
// CAN command mode is asked for (0x421) at power-up and after a reboot (the base in standby), never after its
// remote has taken over: then only enableCanMode(), an operator's act, asks again.
#include <mutex>
#include <string>

#include "fuzzy_walker/core/base/ackermann.h"
#include "fuzzy_walker/core/base/ranger_protocol.h"
#include "fuzzy_walker/io/can_bus.h"

namespace fuzzy_walker {
namespace io {

struct RangerDriverConfig {
  double cmd_timeout{0.1};        // [s] older command -> explicit zero frames (the base's own is 500 ms)
  double feedback_timeout{0.2};   // [s] no 0x211 for this long -> unhealthy
  double reenable_period{0.1};    // [s] at most one 0x421 per period while the base is not in CAN mode
  double bus_error_hold{1.0};     // [s] unhealthy for this long after a bus error frame
  bool require_mode_feedback{true};  // do not move until 0x291 confirms the motion mode
  uint8_t enable_dlc{8};          // 0x421 length: 8 (SDK) or 1 (Hunter sheet)
  core::SpotTurnPolicy spot_turn{core::SpotTurnPolicy::Hold};
  core::SpinBytes spin_bytes{core::SpinBytes::AngularField};
  core::AckermannGeometry geometry;
};

struct RangerStatus {
  bool healthy{false};
  std::string reason;  // first reason it is not healthy, empty when healthy
  bool link_open{false}, feedback_fresh{false}, in_can_mode{false};
  unsigned long frames_sent{0}, send_failures{0}, frames_received{0}, unknown_ids{0}, bad_dlc{0}, bus_errors{0};
  unsigned long zero_frames_timeout{0}, rejected_commands{0}, reenables_sent{0}, fell_out_of_can_mode{0};
  unsigned long held_spot_turns{0}, limited_turns{0};
  unsigned long immediate_stops{0};  // 0x111 sent at once, between ticks, because a turn or the motion ended
  bool remote_took_over{false};      // the remote (or another controller) took the base: no 0x421 until enableCanMode()
  bool bus_off{false};               // the last error frame reported bus-off
  core::RangerFeedback feedback;
};

class RangerDriver {
 public:
  RangerDriver(CanBus& bus, const RangerDriverConfig& config);
  /// Latest command: v [m/s], omega [rad/s]. Non-finite values are rejected and counted (zero is sent instead).
  /// A command that ends the turn (omega 0) or all motion (zero, or rejected) after a frame that had it goes out
  /// at once, not at the next tick: up to a send period (20 ms) sooner, which at 0.5 m/s and 60 deg/s is 1 cm
  /// and 1.2 deg less after a user lets go.
  void setCommand(double v, double omega, double now);
  /// One send period: 0x421 while the base is not in CAN mode (rate-limited), 0x141 when a mode change is due
  /// and the base is stopped, then 0x111 (zero if the command is stale, rejected, or the mode is not settled).
  void tick(double now);
  /// One received frame.
  void onFrame(const io::CanFrame& frame, double now);
  /// An error frame with the kernel's class bits `detail` (io::kCanErrorBusOff and others).
  void onBusError(double now, uint32_t detail = 0);
  /// After the remote has handed control back (an operator's act): ask for CAN command mode again. False, saying
  /// why, while the remote still has the base.
  bool enableCanMode(std::string* why);
  /// Zero frames, and unhealthy with `reason`, until unblock(): for a command topic with a publisher that is not
  /// the expected commander (an intruder). Reversible, unlike inhibit().
  void block(const std::string& reason);
  void unblock();
  /// Refuses motion for good (until the driver is rebuilt): from now on every 0x111 is a zero frame and the
  /// status is unhealthy with `reason`. For a real base that finds a synthetic input source on its ROS graph.
  void inhibit(const std::string& reason);
  /// Zero frames only until `until` [s, the driver's clock]: a real base starts still while the graph is
  /// checked for synthetic input sources.
  void holdUntil(double until);
  RangerStatus status(double now) const;

 private:
  bool stopped() const;
  bool modeOk(uint8_t mode) const;
  void sendMotion(const core::AckermannCommand& cmd);
  CanBus& bus_;
  RangerDriverConfig config_;
  mutable std::mutex mutex_;
  double cmd_v_{0}, cmd_w_{0}, cmd_time_{-1e9};
  bool cmd_valid_{false};
  double last_system_{-1e9}, last_reenable_{-1e9}, last_mode_cmd_{-1e9}, last_bus_error_{-1e9};
  bool mode_known_{false}, was_can_mode_{false};
  bool remote_latched_{false};  // the remote took over: no 0x421 until enableCanMode()
  bool last_sent_moving_{false}, last_sent_turning_{false};  // what the last 0x111 commanded
  std::string inhibited_, blocked_;
  double hold_until_{-1e9};
  RangerStatus st_;
};

}  // namespace io
}  // namespace fuzzy_walker
