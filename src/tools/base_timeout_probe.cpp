// Measures the base's own command timeout: what stops the wheels when this computer stops sending (a crash, a
// freeze) is the Ranger's firmware, whose timeout AgileX does not document for the Mini V3. Drives the base at a
// low speed through the stack's own driver (io::RangerDriver, the one ranger_base runs), stops sending every
// frame, and reads the base's 0x221 feedback until it shows zero. Run it with the wheels off the ground, through
// `rosrun fuzzy_walker base_timeout_check`, which refuses otherwise and writes the result into the walker file.
//
//   base_timeout_probe [--interface socketcan|unix] [--device can0] [--wire NAME] [--speed 0.2] [--drive 2]
//                      [--wait 3]
//
// Prints "command_timeout <s>", "time_to_stop <s>", "cruise <m/s>" on success (exit 0); exit 1 when the base never
// came into CAN mode, never reached the speed, or did not stop within --wait (it is then sent zero frames); exit 2
// for bad arguments. Times on the monotonic clock, from the last 0x111 this program sent.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "fuzzy_walker/core/base/ranger_protocol.h"
#include "fuzzy_walker/io/can_bus.h"
#include "fuzzy_walker/io/ranger_driver.h"

using namespace fuzzy_walker;

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
void sleepUntil(double t) {
  const double d = t - now();
  if (d > 0) std::this_thread::sleep_for(std::chrono::duration<double>(d));
}

struct Feedback {
  std::mutex mutex;
  std::vector<std::pair<double, double>> linear;  // (receipt [s], 0x221 linear [m/s])
};
}  // namespace

int main(int argc, char** argv) {
  std::string interface = "socketcan", device = "can0", wire = "ranger";
  double speed = 0.2, drive = 2.0, wait = 3.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--interface" && more) interface = argv[++i];
    else if (a == "--device" && more) device = argv[++i];
    else if (a == "--wire" && more) wire = argv[++i];
    else if (a == "--speed" && more) speed = std::atof(argv[++i]);
    else if (a == "--drive" && more) drive = std::atof(argv[++i]);
    else if (a == "--wait" && more) wait = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "base_timeout_probe: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if ((interface != "socketcan" && interface != "unix") || !(speed > 0.05 && speed <= 0.5) || !(drive >= 0.5 && drive <= 10) ||
      !(wait >= 0.6 && wait <= 10)) {
    std::fprintf(stderr, "base_timeout_probe: --interface socketcan|unix, 0.05 < --speed <= 0.5 m/s, --drive 0.5-10 s, "
                         "--wait 0.6-10 s\n");
    return 2;
  }
  std::unique_ptr<io::CanBus> bus;
  if (interface == "socketcan") bus.reset(new io::SocketCanBus(device));
  else bus.reset(new io::UnixWireBus(wire, io::UnixWireBus::End::Host, 0x200, 0x600));
  std::string error;
  if (!bus->open(&error)) {
    std::fprintf(stderr, "base_timeout_probe: cannot open the link: %s\n", error.c_str());
    return 1;
  }
  io::RangerDriverConfig cfg;
  cfg.cmd_timeout = 0.5;  // the driver's own watchdog never fires while this program sends
  io::RangerDriver driver(*bus, cfg);
  Feedback fb;
  std::atomic<bool> running{true};
  std::thread rx([&] {
    io::CanFrame f;
    core::RangerFeedback decoded;
    while (running) {
      if (bus->receive(&f, 20) != io::CanRead::Frame) continue;
      const double t = now();
      driver.onFrame(f, t);
      if (core::decodeFeedback(f, &decoded) == core::DecodeResult::MotionState) {
        std::lock_guard<std::mutex> lock(fb.mutex);
        fb.linear.emplace_back(t, decoded.motion.linear);
      }
    }
  });
  auto finish = [&](int code) {
    running = false;
    rx.join();
    return code;
  };
  auto stopFrames = [&](double seconds) {  // explicit zero frames: the base stops whatever its timeout
    const double end = now() + seconds;
    for (double t = now(); t < end; t += 0.02) {
      driver.setCommand(0.0, 0.0, now());
      driver.tick(now());
      sleepUntil(t + 0.02);
    }
  };
  const double period = 0.02;
  // 1. CAN command mode, the base at rest
  double t = now();
  const double ready_by = t + 5.0;
  while (!driver.status(now()).healthy) {
    if (now() > ready_by) {
      std::fprintf(stderr, "base_timeout_probe: the base did not come into CAN command mode within 5 s (%s)\n",
                   driver.status(now()).reason.c_str());
      return finish(1);
    }
    driver.setCommand(0.0, 0.0, now());
    driver.tick(now());
    sleepUntil(t += period);
  }
  // 2. the cruise: `speed` for `drive` seconds
  const double drive_end = now() + drive;
  double last_sent = 0.0;
  for (t = now(); now() < drive_end; t += period) {
    driver.setCommand(speed, 0.0, now());
    driver.tick(now());
    last_sent = now();
    sleepUntil(t + period);
  }
  double cruise = 0.0;
  {
    std::lock_guard<std::mutex> lock(fb.mutex);
    for (const auto& s : fb.linear)
      if (s.first >= last_sent - 0.3 && s.first <= last_sent) cruise = std::max(cruise, s.second);
  }
  if (cruise < 0.5 * speed) {
    std::fprintf(stderr, "base_timeout_probe: the base reported %.3f m/s, not the %.3f m/s commanded (in CAN mode? "
                         "wheels free?)\n", cruise, speed);
    stopFrames(1.0);
    return finish(1);
  }
  // 3. silence: no frame at all; the base's own timeout is what stops it
  double t_decel = -1.0, t_zero = -1.0;
  while (now() < last_sent + wait && t_zero < 0.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::lock_guard<std::mutex> lock(fb.mutex);
    for (const auto& s : fb.linear) {
      if (s.first <= last_sent) continue;
      if (t_decel < 0.0 && s.second < 0.9 * cruise) t_decel = s.first;
      if (t_zero < 0.0 && std::fabs(s.second) < 0.005) t_zero = s.first;
    }
  }
  if (t_zero < 0.0) {
    std::fprintf(stderr, "base_timeout_probe: the base did not stop within %.1f s of the last frame: it has no "
                         "command timeout this short (zero frames sent now)\n", wait);
    stopFrames(1.0);
    return finish(1);
  }
  std::printf("command_timeout %.3f\ntime_to_stop %.3f\ncruise %.3f\n", t_decel - last_sent, t_zero - last_sent, cruise);
  std::fflush(stdout);
  stopFrames(0.2);
  return finish(0);
}
