#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "fuzzy_walker/io/ranger_driver.h"
#include "can_frame_helpers.h"

using namespace fuzzy_walker;
using namespace fuzzy_walker::core;
using fuzzy_walker::io::CanFrame;

namespace {

struct Rig {
  std::shared_ptr<io::InProcessWire> wire{std::make_shared<io::InProcessWire>()};
  std::unique_ptr<io::CanBus> host{wire->endpoint()}, base{wire->endpoint()};
  io::RangerDriver driver{*host, io::RangerDriverConfig()};
  Rig() {
    host->open(nullptr);
    base->open(nullptr);
  }
  std::vector<CanFrame> drain() {
    std::vector<CanFrame> out;
    CanFrame f;
    while (base->receive(&f, 0) == io::CanRead::Frame) out.push_back(f);
    return out;
  }
  void feed(const CanFrame& f, double now) { driver.onFrame(f, now); }
  void baseReady(double now, uint8_t control_mode = ranger::CONTROL_CAN) {
    feed(frame(0x211, {0, control_mode, 0, 240, 0, 0, 0, 0}), now);
    feed(frame(0x291, {0, 0}), now);
  }
  static int16_t linear(const CanFrame& f) { return static_cast<int16_t>(f.data[0] << 8 | f.data[1]); }
};
}  // namespace

TEST(RangerDriver, StartsByEnablingCanModeAndSendsZeroUntilReady) {
  Rig r;
  r.driver.setCommand(0.4, 0.0, 0.0);
  r.driver.tick(0.0);
  auto frames = r.drain();
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].id, 0x421u);  // standby at power-up: ask for CAN command mode
  EXPECT_EQ(frames[0].data[0], 1);
  EXPECT_EQ(frames[1].id, 0x141u);  // motion mode unknown and the base at rest: ask for Double Ackermann
  EXPECT_EQ(frames[1].data[0], ranger::MODE_DUAL_ACKERMANN);
  EXPECT_EQ(frames[2].id, 0x111u);
  EXPECT_EQ(Rig::linear(frames[2]), 0);  // no mode confirmation yet: do not move
  EXPECT_FALSE(r.driver.status(0.0).healthy);
}

TEST(RangerDriver, DrivesWhenReadyAndZeroesAfterTheTimeout) {
  Rig r;
  r.baseReady(0.0);
  r.driver.setCommand(0.4, 0.0, 0.0);
  r.driver.tick(0.02);
  auto frames = r.drain();
  ASSERT_EQ(frames.size(), 1u);  // in CAN mode: no 0x421
  EXPECT_EQ(Rig::linear(frames[0]), 400);
  EXPECT_TRUE(r.driver.status(0.02).healthy) << r.driver.status(0.02).reason;
  r.baseReady(0.1);
  r.driver.tick(0.1);  // 100 ms old: still fresh
  EXPECT_EQ(Rig::linear(r.drain().back()), 400);
  r.baseReady(0.12);
  r.driver.tick(0.12);  // older than cmd_timeout (0.1 s): explicit zero
  EXPECT_EQ(Rig::linear(r.drain().back()), 0);
  EXPECT_EQ(r.driver.status(0.12).zero_frames_timeout, 1u);
}

TEST(RangerDriver, ReenablesAfterStandbyOrRemote) {
  Rig r;
  r.baseReady(0.0);
  r.driver.tick(0.0);
  r.drain();
  r.feed(frame(0x211, {0, ranger::CONTROL_STANDBY, 0, 240, 0, 0, 0, 0}), 0.05);  // the base rebooted
  r.driver.tick(0.06);
  auto frames = r.drain();
  ASSERT_GE(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, 0x421u);
  const io::RangerStatus s = r.driver.status(0.06);
  EXPECT_EQ(s.fell_out_of_can_mode, 1u);
  EXPECT_FALSE(s.healthy);
  EXPECT_EQ(s.reason, "base not in CAN mode");
  r.driver.tick(0.08);  // rate-limited: not again within reenable_period
  frames = r.drain();
  EXPECT_EQ(frames.size(), 1u);
  r.feed(frame(0x211, {0, ranger::CONTROL_RC, 0, 240, 0, 0, 0, 0}), 0.1);
  EXPECT_EQ(r.driver.status(0.1).reason, "remote control active");
}

// After the remote took over, CAN mode is never asked for by itself, even once the base is in standby again: the
// operator hands control back (enableCanMode), refused while the remote still has it.
TEST(RangerDriver, NeverReenablesAfterTheRemoteTookOverUntilAnOperatorDoes) {
  Rig r;
  r.baseReady(0.0);
  r.driver.tick(0.0);
  r.drain();
  r.feed(frame(0x211, {0, ranger::CONTROL_RC, 0, 240, 0, 0, 0, 0}), 0.05);  // the remote takes the base
  for (double t = 0.06; t < 1.0; t += 0.02) r.driver.tick(t);
  for (const CanFrame& f : r.drain()) EXPECT_NE(f.id, 0x421u) << "0x421 while the remote has the base";
  std::string why;
  EXPECT_FALSE(r.driver.enableCanMode(&why));
  EXPECT_NE(why.find("remote still has the base"), std::string::npos) << why;
  for (double t = 1.0; t < 2.0; t += 0.02) {  // the remote hands back: the base reports standby
    r.feed(frame(0x211, {0, ranger::CONTROL_STANDBY, 0, 240, 0, 0, 0, 0}), t);
    r.driver.tick(t);
  }
  for (const CanFrame& f : r.drain()) EXPECT_NE(f.id, 0x421u) << "0x421 by itself after a remote take-over";
  const io::RangerStatus s = r.driver.status(2.0);
  EXPECT_TRUE(s.remote_took_over);
  EXPECT_FALSE(s.healthy);
  EXPECT_NE(s.reason.find("re-enable CAN mode"), std::string::npos) << s.reason;
  ASSERT_TRUE(r.driver.enableCanMode(&why)) << why;
  r.driver.tick(2.02);
  auto frames = r.drain();
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames[0].id, 0x421u);
  EXPECT_FALSE(r.driver.status(2.02).remote_took_over);
  // a reboot after that asks again by itself, as at power-up
  r.baseReady(2.1);
  r.feed(frame(0x211, {0, ranger::CONTROL_STANDBY, 0, 240, 0, 0, 0, 0}), 2.2);
  r.driver.tick(2.22);
  frames = r.drain();
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames[0].id, 0x421u);
}

// An intruder on the command topic blocks motion (zero frames, unhealthy with the reason) until it is gone.
TEST(RangerDriver, ABlockedDriverSendsZeroUntilUnblocked) {
  Rig r;
  r.baseReady(0.0);
  r.driver.setCommand(0.4, 0.0, 0.0);
  r.driver.tick(0.0);
  EXPECT_EQ(Rig::linear(r.drain().back()), 400);
  r.driver.block("intruder: /rostopic_123");
  r.driver.setCommand(0.4, 0.3, 0.01);
  r.driver.tick(0.02);
  EXPECT_EQ(Rig::linear(r.drain().back()), 0);
  EXPECT_EQ(r.driver.status(0.02).reason, "intruder: /rostopic_123");
  r.driver.unblock();
  r.driver.setCommand(0.4, 0.0, 0.03);
  r.driver.tick(0.04);
  EXPECT_EQ(Rig::linear(r.drain().back()), 400);
  EXPECT_TRUE(r.driver.status(0.04).healthy);
}

// A stop, or the end of a turn, goes out when it is commanded, not at the next tick.
TEST(RangerDriver, AStopOrTheEndOfATurnIsSentAtOnce) {
  Rig r;
  r.baseReady(0.0);
  r.driver.setCommand(0.5, 1.0, 0.0);
  r.driver.tick(0.02);
  auto frames = r.drain();
  ASSERT_EQ(frames.size(), 1u);
  const int16_t steer = static_cast<int16_t>(frames[0].data[6] << 8 | frames[0].data[7]);
  EXPECT_GT(steer, 0);  // turning left
  r.driver.setCommand(0.5, 1.0, 0.03);  // the same command: waits for the tick
  EXPECT_TRUE(r.drain().empty());
  r.driver.setCommand(0.45, 0.0, 0.035);  // the turn ends: straight at once, at the commanded speed
  frames = r.drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, 0x111u);
  EXPECT_EQ(Rig::linear(frames[0]), 450);
  EXPECT_EQ(frames[0].data[6] << 8 | frames[0].data[7], 0);
  r.driver.setCommand(0.3, 0.0, 0.038);  // slower, still straight: the tick will carry it
  EXPECT_TRUE(r.drain().empty());
  r.driver.setCommand(0.0, 0.0, 0.039);  // the stop: at once
  frames = r.drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(Rig::linear(frames[0]), 0);
  r.driver.setCommand(0.0, 0.0, 0.040);  // already stopped: nothing extra
  EXPECT_TRUE(r.drain().empty());
  EXPECT_EQ(r.driver.status(0.04).immediate_stops, 2u);
  // a rejected command after motion is a stop too
  r.driver.setCommand(0.4, 0.0, 0.05);
  r.driver.tick(0.06);
  r.drain();
  r.driver.setCommand(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.07);
  frames = r.drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(Rig::linear(frames[0]), 0);
}

TEST(RangerDriver, RejectsBadCommandsAndCountsBadFrames) {
  Rig r;
  r.baseReady(0.0);
  r.driver.setCommand(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  r.driver.tick(0.01);
  EXPECT_EQ(Rig::linear(r.drain().back()), 0);
  r.feed(frame(0x231, {1, 2, 3, 4, 5, 6, 7, 8}), 0.01);
  r.feed(frame(0x221, {1, 2, 3}), 0.01);
  const io::RangerStatus s = r.driver.status(0.01);
  EXPECT_EQ(s.rejected_commands, 1u);
  EXPECT_EQ(s.unknown_ids, 1u);
  EXPECT_EQ(s.bad_dlc, 1u);
}

TEST(RangerDriver, HealthReasons) {
  Rig r;
  r.baseReady(0.0);
  EXPECT_TRUE(r.driver.status(0.0).healthy);
  EXPECT_EQ(r.driver.status(0.5).reason, "no system state from the base");
  r.feed(frame(0x211, {1, 1, 0, 240, 0, 0, 0, 0}), 1.0);
  EXPECT_EQ(r.driver.status(1.0).reason, "base e-stop");
  r.feed(frame(0x211, {0, 1, 0, 240, 0x01, 0x00, 0, 0}), 1.0);
  EXPECT_EQ(r.driver.status(1.0).reason, "base error code");
  r.feed(frame(0x211, {0, 1, 0, 240, 0, 0, 0, 0}), 1.0);
  r.driver.onBusError(1.0);
  EXPECT_EQ(r.driver.status(1.5).reason, "CAN bus error");
  r.driver.onBusError(1.0, io::kCanErrorBusOff);
  EXPECT_NE(r.driver.status(1.5).reason.find("CAN bus-off"), std::string::npos);
  EXPECT_TRUE(r.driver.status(1.15).feedback_fresh);
  r.host->close();
  EXPECT_EQ(r.driver.status(1.1).reason, "CAN link down");
}

TEST(RangerDriver, SpotTurnIsHeldAndModeChangesOnlyAtRest) {
  io::RangerDriverConfig cfg;
  cfg.spot_turn = SpotTurnPolicy::Spin;
  auto wire = std::make_shared<io::InProcessWire>();
  auto host = wire->endpoint(), base = wire->endpoint();
  host->open(nullptr);
  base->open(nullptr);
  io::RangerDriver d(*host, cfg);
  d.onFrame(frame(0x211, {0, 1, 0, 240, 0, 0, 0, 0}), 0.0);
  d.onFrame(frame(0x291, {0, 0}), 0.0);
  d.onFrame(frame(0x221, {0x01, 0x2C, 0, 0, 0, 0, 0, 0}), 0.0);  // moving at 0.3 m/s
  d.setCommand(0.0, 0.5, 0.0);  // spot turn: needs spin mode
  d.tick(0.0);
  CanFrame f;
  std::vector<CanFrame> frames;
  while (base->receive(&f, 0) == io::CanRead::Frame) frames.push_back(f);
  ASSERT_EQ(frames.size(), 1u);  // moving: no 0x141 yet, just a zero 0x111
  EXPECT_EQ(frames[0].id, 0x111u);
  d.onFrame(frame(0x221, {0, 0, 0, 0, 0, 0, 0, 0}), 0.02);  // stopped
  d.setCommand(0.0, 0.5, 0.02);
  d.tick(0.02);
  frames.clear();
  while (base->receive(&f, 0) == io::CanRead::Frame) frames.push_back(f);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].id, 0x141u);
  EXPECT_EQ(frames[0].data[0], ranger::MODE_SPIN);
  d.onFrame(frame(0x291, {2, 0}), 0.03);
  d.setCommand(0.0, 0.5, 0.04);
  d.tick(0.04);
  ASSERT_EQ(base->receive(&f, 0), io::CanRead::Frame);
  EXPECT_EQ(static_cast<int16_t>(f.data[2] << 8 | f.data[3]), 500);  // spin rate in bytes 2-3
}

TEST(RangerDriver, InhibitedDriverSendsOnlyZeroFramesForGood) {
  Rig r;
  r.baseReady(0.0);
  r.driver.setCommand(0.4, 0.3, 0.0);
  r.driver.tick(0.02);
  auto frames = r.drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(Rig::linear(frames[0]), 400);
  r.driver.inhibit("synthetic input source 'demo' on this ROS master");
  for (int i = 2; i < 10; ++i) {  // fresh commands keep coming: still zero, whatever they say
    r.baseReady(0.01 * i);
    r.driver.setCommand(0.4, 0.3, 0.01 * i);
    r.driver.tick(0.01 * i + 0.005);
    for (const CanFrame& f : r.drain()) {
      if (f.id != 0x111u) continue;
      for (int b = 0; b < 8; ++b) EXPECT_EQ(f.data[b], 0) << "byte " << b;
    }
  }
  const io::RangerStatus s = r.driver.status(0.1);
  EXPECT_FALSE(s.healthy);
  EXPECT_NE(s.reason.find("synthetic"), std::string::npos) << s.reason;
}

TEST(RangerDriver, HoldsStillUntilTheStartHoldEnds) {
  Rig r;
  r.driver.holdUntil(1.0);
  for (int i = 0; i < 60; ++i) {
    const double t = 0.02 * i;
    r.baseReady(t);
    r.driver.setCommand(0.3, 0.0, t);
    r.driver.tick(t + 0.001);
    for (const CanFrame& f : r.drain()) {
      if (f.id == 0x111u) {
        EXPECT_EQ(Rig::linear(f), t + 0.001 < 1.0 ? 0 : 300) << "t = " << t;
      }
    }
  }
}

// The nodelet's threads: the send timer, the receive thread, command callbacks and diagnostics, all at once.
// Checks behaviour loosely; its point is ThreadSanitizer (fuzzy_walker_tsan_test runs this file too).
TEST(RangerDriver, ConcurrentTicksFramesCommandsAndStatus) {
  Rig r;
  std::atomic<bool> running{true};
  std::atomic<int> ticks{0};
  const auto t0 = std::chrono::steady_clock::now();
  auto now = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::thread tick([&] {
    while (running) {
      r.driver.tick(now());
      ++ticks;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  std::thread rx([&] {
    while (running) {
      r.baseReady(now());
      r.drain();
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  });
  std::thread cmd([&] {
    for (int k = 0; running; ++k) {
      r.driver.setCommand(0.3, k % 2 ? 0.2 : -0.2, now());
      std::this_thread::sleep_for(std::chrono::microseconds(700));
    }
  });
  bool healthy = false;
  for (int k = 0; k < 300; ++k) {
    healthy = healthy || r.driver.status(now()).healthy;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  running = false;
  tick.join();
  rx.join();
  cmd.join();
  EXPECT_GT(ticks.load(), 100);
  EXPECT_TRUE(healthy);
  EXPECT_GT(r.driver.status(now()).frames_sent, 100u);
}
