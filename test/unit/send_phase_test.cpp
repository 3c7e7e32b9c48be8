#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "fuzzy_walker/core/base/send_phase.h"

namespace {
using fuzzy_walker::core::SendPhase;
constexpr double kPeriod = 1.0 / 50.0;  // [s] the base's 50 Hz send tick

// Frames from a tick that starts at t = 0 and follows `phase`, command n at offset + n periods + jitter(n): the
// age of the newest command at each frame and the intervals between frames, after `settle` s.
struct TickRun {
  std::vector<double> ages, intervals;
};
TickRun runTick(SendPhase* phase, double offset, const std::function<double(int)>& jitter, double seconds,
                double settle) {
  TickRun r;
  double frame = 0.0, command = offset + jitter(0), last_command = -1.0;
  int n = 0;
  while (frame < seconds) {
    while (command <= frame) {  // every command that arrived before this frame
      phase->onCommand(command);
      last_command = command;
      ++n;
      command = offset + n * kPeriod + jitter(n);
    }
    const double next = phase->next(frame);
    if (frame >= settle) {
      if (last_command >= 0) r.ages.push_back(frame - last_command);
      r.intervals.push_back(next - frame);
    }
    frame = next;
  }
  return r;
}
// the same with the arrivals `jitter` early and late in turn
TickRun runTick(SendPhase* phase, double offset, double jitter, double seconds, double settle) {
  return runTick(phase, offset, [jitter](int n) { return (n % 2) ? jitter : -jitter; }, seconds, settle);
}
}  // namespace

TEST(SendPhase, FramesLockToTheCommandsWithASteadyInterval) {
  SendPhase locked(kPeriod, 0.002);
  const TickRun r = runTick(&locked, 0.0073, 0.0004, 10.0, 2.0);
  ASSERT_GT(r.ages.size(), 300u);
  for (double a : r.ages) {
    // a fixed, small age: the delay, give or take the jitter (and the estimate's own wobble, 1/9 of it, from the
    // 0.2 gain on alternating arrivals)
    EXPECT_GE(a, 0.002 - 0.0004 * 10 / 9 - 1e-9);
    EXPECT_LE(a, 0.002 + 0.0004 * 10 / 9 + 1e-9);
  }
  for (double i : r.intervals) {
    EXPECT_GE(i, 0.9 * kPeriod - 1e-9);
    EXPECT_LE(i, 1.1 * kPeriod + 1e-9);
  }
  // the same commands on a free-running tick: ages spread over the period
  SendPhase off(kPeriod, -1.0);  // an invalid delay: free-running
  const TickRun f = runTick(&off, 0.0073, 0.0004, 10.0, 2.0);
  double worst = 0;
  for (double a : f.ages) worst = std::max(worst, a);
  EXPECT_GT(worst, 0.012);
  for (double i : f.intervals) EXPECT_NEAR(i, kPeriod, 1e-12);
}

TEST(SendPhase, WhileLockingNoIntervalLeavesTheSlewBound) {
  SendPhase p(kPeriod, 0.002, 0.1);
  const TickRun r = runTick(&p, 0.0099, 0.0, 1.0, 0.0);  // commands half a period away from the tick's start
  for (double i : r.intervals) {
    EXPECT_GE(i, 0.9 * kPeriod - 1e-9);
    EXPECT_LE(i, 1.1 * kPeriod + 1e-9);
  }
  EXPECT_NEAR(r.ages.back(), 0.002, 1e-6);  // locked within the second
}

TEST(SendPhase, OneLateCommandMovesThePhaseLittle) {
  SendPhase p(kPeriod, 0.002);
  for (int i = 0; i < 20; ++i) p.onCommand(1.0 + i * kPeriod);
  const double before = p.arrival();
  p.onCommand(1.0 + 20 * kPeriod + 0.008);  // 8 ms late (a stall of the controller's process)
  EXPECT_NEAR(p.arrival() - (before + kPeriod), 0.2 * 0.008, 1e-9);
  p.onCommand(1.0 + 21 * kPeriod);  // back on the grid
  EXPECT_NEAR(p.arrival(), 1.0 + 21 * kPeriod + 0.8 * 0.2 * 0.008, 1e-9);
}

TEST(SendPhase, AGapOrAClockStepStartsTheGridOver) {
  SendPhase p(kPeriod, 0.002, 0.1, 0.5);
  EXPECT_FALSE(p.locked());
  EXPECT_DOUBLE_EQ(p.next(3.0), 3.0 + kPeriod);  // no command yet: free-running
  p.onCommand(1.0);
  p.onCommand(1.0 + kPeriod);
  p.onCommand(2.0 + 0.0071);  // after 0.98 s without commands
  EXPECT_DOUBLE_EQ(p.arrival(), 2.0071);
  p.onCommand(0.5);  // the clock went back
  EXPECT_DOUBLE_EQ(p.arrival(), 0.5);
  p.onCommand(std::nan(""));  // ignored
  EXPECT_DOUBLE_EQ(p.arrival(), 0.5);
  EXPECT_TRUE(std::isfinite(p.next(0.51)));
}

TEST(SendPhase, AbsurdSettingsRunFree) {
  for (const SendPhase& p : {SendPhase(kPeriod, 0.011), SendPhase(kPeriod, 0.002, 0.0), SendPhase(kPeriod, 0.002, 0.6),
                             SendPhase(kPeriod, std::nan("")), SendPhase(kPeriod, 0.002, 0.1, 0.01),
                             SendPhase(kPeriod, 0.002, 0.1, 0.5, 0.010), SendPhase(kPeriod, 0.002, 0.1, 0.5, std::nan("")),
                             SendPhase(kPeriod, 0.002, 0.1, 0.5, 0.009, 0)}) {
    SendPhase q = p;
    q.onCommand(1.0077);
    EXPECT_FALSE(q.locked());
    EXPECT_DOUBLE_EQ(q.next(1.01), 1.01 + kPeriod);
  }
}

// A loaded computer: commands 0.1 ms apart from the grid but one in fifty 4.5 ms late (the controller's thread
// waited for a core). With the fixed 2 ms delay each late one misses its frame, which repeats a command a period
// older; with the adaptive delay (at most 9 ms) the frames move to 2 ms after the latest arrival and none is missed.
TEST(SendPhase, TheAdaptiveDelayCoversTheArrivalsJitter) {
  const auto loaded = [](int n) { return (n % 50 == 25) ? 0.0045 : ((n % 2) ? 0.0001 : -0.0001); };
  SendPhase fixed(kPeriod, 0.002);
  SendPhase adaptive(kPeriod, 0.002, 0.1, 0.5, 0.009);
  const TickRun f = runTick(&fixed, 0.0073, loaded, 10.0, 2.0);
  const TickRun a = runTick(&adaptive, 0.0073, loaded, 10.0, 2.0);
  ASSERT_GT(a.ages.size(), 300u);
  const auto repeats = [](const TickRun& r) {
    return std::count_if(r.ages.begin(), r.ages.end(), [](double age) { return age > kPeriod; });
  };
  EXPECT_GE(repeats(f), 7);  // a late command every second, 8 seconds
  EXPECT_EQ(repeats(a), 0);
  // at most the delay, plus the grid's pull toward a late command (a fifth of it) and the jitter
  for (double age : a.ages) EXPECT_LE(age, 0.002 + 0.0045 + 0.2 * 0.0045 + 0.0003);
  EXPECT_NEAR(adaptive.delay(), 0.002 + 0.0045, 0.001);
  for (double i : a.intervals) {
    EXPECT_GE(i, 0.9 * kPeriod - 1e-9);
    EXPECT_LE(i, 1.1 * kPeriod + 1e-9);
  }
}

TEST(SendPhase, TheAdaptiveDelayComesBackAfterAWindowAndStopsAtItsCeiling) {
  SendPhase p(kPeriod, 0.002, 0.1, 0.5, 0.006, 100);
  double t = 1.0;
  for (int i = 0; i < 20; ++i) p.onCommand(t += kPeriod);
  EXPECT_DOUBLE_EQ(p.delay(), 0.002);  // on the grid: the floor
  p.onCommand((t += kPeriod) + 0.008);  // 8 ms late: 10 ms wanted, 6 ms the ceiling
  EXPECT_DOUBLE_EQ(p.delay(), 0.006);
  for (int i = 0; i < 98; ++i) p.onCommand(t += kPeriod);
  EXPECT_GT(p.delay(), 0.002);  // the late one is still in the window (and the grid still settling)
  for (int i = 0; i < 60; ++i) p.onCommand(t += kPeriod);
  EXPECT_NEAR(p.delay(), 0.002, 1e-5);  // out of it
  // a fixed delay stays put
  SendPhase fixed(kPeriod, 0.002);
  for (int i = 0; i < 20; ++i) fixed.onCommand(1.0 + i * kPeriod + ((i == 10) ? 0.008 : 0.0));
  EXPECT_DOUBLE_EQ(fixed.delay(), 0.002);
}
