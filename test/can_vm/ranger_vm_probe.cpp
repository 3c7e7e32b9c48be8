// Runs the Ranger driver on a real kernel CAN interface (vcan0 in the test VM): a fresh command until the
// file /tmp/cmd_stop appears, then none, until /tmp/probe_stop appears; candump checks the stream, the zero
// frames after the timeout and the re-enable. As RangerBase does, one thread owns the link (opens, reads,
// closes and reopens it when the interface goes down and up) while the 50 Hz tick sends from another. Prints
// its phase times (CLOCK_REALTIME, the clock of candump's timestamps) and what it decoded.
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <thread>
#include <unistd.h>

#include "fuzzy_walker/io/can_bus.h"
#include "fuzzy_walker/io/ranger_driver.h"

using namespace fuzzy_walker;

static double realtime() {
  timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(int argc, char** argv) {
  const std::string iface = argc > 1 ? argv[1] : "vcan0";
  const double run_for = argc > 2 ? std::atof(argv[2]) : 60.0;  // [s] at most
  io::SocketCanBus bus(iface);
  std::string error;
  if (!bus.open(&error)) {
    std::printf("PROBE_ERROR %s\n", error.c_str());
    return 2;
  }
  // the socket is bound: frames sent from now on are queued for the receive thread. The VM's init waits for
  // this file before it plays the one-off feedback frames (a fixed 0.2 s wait lost them on a loaded host).
  if (std::FILE* ready = std::fopen("/tmp/probe_ready", "w")) std::fclose(ready);
  io::RangerDriver driver(bus, io::RangerDriverConfig());
  std::atomic<bool> running{true};
  std::atomic<unsigned long> reopens{0}, closes{0};
  std::thread rx([&] {  // the link's owner
    io::CanFrame f;
    uint32_t detail = 0;
    bool was_open = true;
    while (running) {
      if (!bus.isOpen()) {
        if (was_open) ++closes;
        was_open = false;
        if (!bus.open(nullptr)) {
          usleep(10000);
          continue;
        }
        was_open = true;
        ++reopens;
      }
      const io::CanRead r = bus.receive(&f, 20, &detail);
      if (r == io::CanRead::Frame) driver.onFrame(f, realtime());
      else if (r == io::CanRead::BusError) driver.onBusError(realtime());
    }
  });
  const double start = realtime();
  std::printf("PROBE_START %.6f\n", start);
  timespec next;
  clock_gettime(CLOCK_REALTIME, &next);
  bool stopped_commanding = false;
  for (;;) {
    const double now = realtime();
    if (now - start >= run_for || access("/tmp/probe_stop", F_OK) == 0) break;
    if (!stopped_commanding && access("/tmp/cmd_stop", F_OK) != 0)
      driver.setCommand(0.3, 0.2, now);  // v 0.3 m/s, 0.2 rad/s: R = 1.5 m
    else if (!stopped_commanding) {
      stopped_commanding = true;
      std::printf("PROBE_COMMAND_STOP %.6f\n", now);
    }
    driver.tick(now);
    next.tv_nsec += 20000000;  // 50 Hz, absolute deadlines so the period does not drift
    if (next.tv_nsec >= 1000000000) {
      next.tv_nsec -= 1000000000;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_REALTIME, TIMER_ABSTIME, &next, nullptr);
  }
  running = false;
  rx.join();
  const io::RangerStatus s = driver.status(realtime());
  std::printf("PROBE_REPORT vehicle_state=%d control_mode=%d battery=%.1f error_code=%d linear=%.3f angular=%.3f "
              "steering=%.3f mode=%d bms_soc=%d bms_voltage=%.1f bms_current=%.1f bms_temp=%.1f unknown=%lu bad_dlc=%lu "
              "fell_out=%lu reenables=%lu sent=%lu send_failures=%lu rejected=%lu closes=%lu reopens=%lu\n",
              s.feedback.system.vehicle_state, s.feedback.system.control_mode, s.feedback.system.battery_voltage,
              s.feedback.system.error_code, s.feedback.motion.linear, s.feedback.motion.angular, s.feedback.motion.steering,
              s.feedback.mode.motion_mode, s.feedback.bms.soc, s.feedback.bms.voltage, s.feedback.bms.current,
              s.feedback.bms.temperature, s.unknown_ids, s.bad_dlc, s.fell_out_of_can_mode, s.reenables_sent,
              s.frames_sent, s.send_failures, s.rejected_commands, closes.load(), reopens.load());
  return 0;
}
