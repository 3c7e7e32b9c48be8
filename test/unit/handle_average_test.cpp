// The decimated ft/handle (HandleStage ~handle_rate): the boxcar mean and its contact, the output schedule on the
// samples' stamps, and what the controller's 50 Hz step sees of a 2 Hz wrist twist on a vibrating handle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "fuzzy_walker/core/ft/handle_average.h"

using fuzzy_walker::core::Contact;
using fuzzy_walker::core::HandleAverager;
using fuzzy_walker::core::HandleSample;
using fuzzy_walker::core::OutputGate;

namespace {
HandleSample sample(double push, double torque, Contact c = Contact::Held) {
  HandleSample s;
  s.push = push;
  s.vertical_load = 2 * push;
  s.yaw_torque = torque;
  s.grip_torque = -torque;
  s.effort = push + 1;
  s.contact = c;
  return s;
}
}  // namespace

TEST(HandleAverager, TheMeanOfTheWindowAndItsMostCautiousContact) {
  HandleAverager a;
  HandleSample out;
  EXPECT_FALSE(a.take(&out));  // nothing to average
  a.add(sample(10, 1.0));
  a.add(sample(20, 2.0, Contact::Doubtful));
  a.add(sample(30, 3.0));
  EXPECT_EQ(a.count(), 3u);
  ASSERT_TRUE(a.take(&out));
  EXPECT_DOUBLE_EQ(out.push, 20.0);
  EXPECT_DOUBLE_EQ(out.vertical_load, 40.0);
  EXPECT_DOUBLE_EQ(out.yaw_torque, 2.0);
  EXPECT_DOUBLE_EQ(out.grip_torque, -2.0);
  EXPECT_DOUBLE_EQ(out.effort, 21.0);
  EXPECT_EQ(out.contact, Contact::Doubtful);  // one doubtful sample is enough
  EXPECT_EQ(a.count(), 0u);
  a.add(sample(5, 0.5));
  a.add(sample(5, 0.5, Contact::Released));
  ASSERT_TRUE(a.take(&out));
  EXPECT_EQ(out.contact, Contact::Released);  // a new window: the earlier one's contact does not carry over
  a.add(sample(5, 0.5));
  ASSERT_TRUE(a.take(&out));
  EXPECT_EQ(out.contact, Contact::Held);
}

TEST(OutputGate, OncePerPeriodOnTheSamplesOwnStamps) {
  OutputGate g;
  EXPECT_TRUE(g.due(0.0));  // rate 0: every sample
  EXPECT_TRUE(g.due(0.0));
  EXPECT_FALSE(g.configure(-1.0));
  EXPECT_FALSE(g.configure(NAN));
  ASSERT_TRUE(g.configure(100.0));
  EXPECT_DOUBLE_EQ(g.rate(), 100.0);
  // 1 kHz stamps over 2 s: exact ones give every tenth sample; with +-0.2 ms of jitter (a sample clock that is
  // not perfectly even) the output stays at 100 per second, each 9-11 samples after the previous one
  for (double jitter_ms : {0.0, 0.2}) {
    ASSERT_TRUE(g.configure(100.0));
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> jitter(-jitter_ms * 1e-3, jitter_ms * 1e-3);
    int outputs = 0, last = -10, shortest = 1000, longest = 0;
    for (int i = 0; i < 2000; ++i) {
      if (g.due(1.0 + i * 1e-3 + jitter(rng))) {
        ++outputs;
        if (outputs > 1) {
          shortest = std::min(shortest, i - last);
          longest = std::max(longest, i - last);
        }
        last = i;
      }
    }
    if (jitter_ms == 0.0) {
      EXPECT_EQ(outputs, 200);
      EXPECT_EQ(shortest, 10);
      EXPECT_EQ(longest, 10);
    } else {
      EXPECT_NEAR(outputs, 200, 1);
      EXPECT_GE(shortest, 9);
      EXPECT_LE(longest, 11);
    }
  }
  // a gap in the stream: the schedule restarts at the first sample after it, with no burst of catch-up outputs
  EXPECT_TRUE(g.due(5.0));
  EXPECT_FALSE(g.due(5.001));
  EXPECT_TRUE(g.due(5.010));
  // a stamp that goes back (the sensor restarted its clock): a new schedule from there
  EXPECT_TRUE(g.due(1.0));
  EXPECT_FALSE(g.due(1.005));
}

// The controller steps every 20 ms on the newest ft/handle message. The handle carries a 2 Hz wrist twist
// (1 N m) plus a vibration above the controller's Nyquist frequency (0.3 N m at 83 Hz, e.g. the frame ringing
// as the wheels roll) and sensor noise (0.1 N m). Fed every 1 kHz sample, the step point-samples the vibration,
// which aliases to 17 Hz at full amplitude; fed the 100 Hz boxcar mean, it sees the vibration at a fifth and the
// noise at a third, for a lag of half a window (5 ms).
TEST(HandleAverager, TracksATwoHertzTwistBetterThanPointSampling) {
  const double kTwist = 1.0, kVibration = 0.3, kNoise = 0.1;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, kNoise);
  double err2[3] = {0, 0, 0};  // every sample, 100 Hz mean, 50 Hz mean
  const double rates[3] = {0.0, 100.0, 50.0};
  OutputGate gate[3];
  HandleAverager avg[3];
  double newest[3] = {0, 0, 0};
  int steps = 0;
  for (int k = 0; k < 3; ++k) gate[k].configure(rates[k]);
  double next_step = 0.5037;  // the control instants have a phase of their own
  for (int i = 0; i < 20000; ++i) {  // 20 s at 1 kHz
    const double t = i * 1e-3;
    const double truth = kTwist * std::sin(2 * M_PI * 2.0 * t);
    const double measured = truth + kVibration * std::sin(2 * M_PI * 83.0 * t + 0.4) + noise(rng);
    for (int k = 0; k < 3; ++k) {
      avg[k].add(sample(15.0, measured));
      HandleSample out;
      if (gate[k].due(t) && avg[k].take(&out)) newest[k] = out.yaw_torque;
    }
    if (t >= next_step) {
      for (int k = 0; k < 3; ++k) err2[k] += (newest[k] - truth) * (newest[k] - truth);
      ++steps;
      next_step += 0.02;
    }
  }
  double rms[3];
  for (int k = 0; k < 3; ++k) rms[k] = std::sqrt(err2[k] / steps);
  std::printf("2 Hz twist at the 50 Hz step, rms error [N m]: every sample %.3f, 100 Hz mean %.3f, 50 Hz mean %.3f\n",
              rms[0], rms[1], rms[2]);
  EXPECT_LT(rms[1], 0.5 * rms[0]);
  EXPECT_LT(rms[2], rms[0]);
}

TEST(OutputGate, NextDueIsTheStampThatClosesTheWindow) {
  fuzzy_walker::core::OutputGate gate;
  ASSERT_TRUE(gate.configure(100.0));
  EXPECT_TRUE(std::isnan(gate.nextDue()));  // nothing seen yet
  EXPECT_TRUE(gate.due(5.000));
  EXPECT_NEAR(gate.nextDue(), 5.010, 1e-12);
  EXPECT_FALSE(gate.due(5.004));
  EXPECT_NEAR(gate.nextDue(), 5.010, 1e-12);
  EXPECT_TRUE(gate.due(5.010));
  EXPECT_NEAR(gate.nextDue(), 5.020, 1e-12);
  ASSERT_TRUE(gate.configure(0.0));
  EXPECT_TRUE(std::isnan(gate.nextDue()));  // every sample closes a window: nothing to wait for
}

TEST(CoalesceSleep, UntilMarginBeforeTheClosingSampleAndNeverLonger) {
  // 1 kHz samples, a window closing at 10.010 s: after the sample of 10.002 the thread may sleep until 10.0085
  EXPECT_NEAR(fuzzy_walker::core::coalesceSleep(10.010, 10.002, 0.0015, 0.010), 0.0065, 1e-12);
  EXPECT_NEAR(fuzzy_walker::core::coalesceSleep(10.050, 10.002, 0.0015, 0.010), 0.010, 1e-12);  // capped
  EXPECT_EQ(fuzzy_walker::core::coalesceSleep(10.010, 10.0080, 0.0015, 0.010), 0.0);  // under a millisecond: read on
  EXPECT_EQ(fuzzy_walker::core::coalesceSleep(10.010, 10.0095, 0.0015, 0.010), 0.0);  // already within the margin
  EXPECT_EQ(fuzzy_walker::core::coalesceSleep(10.010, 10.020, 0.0015, 0.010), 0.0);   // the closing sample is late
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(fuzzy_walker::core::coalesceSleep(nan, 10.0, 0.0015, 0.010), 0.0);  // no window (rate 0, or not started)
  EXPECT_EQ(fuzzy_walker::core::coalesceSleep(10.010, nan, 0.0015, 0.010), 0.0);
  EXPECT_EQ(fuzzy_walker::core::coalesceSleep(10.010, 10.002, -0.001, 0.010), 0.0);
  EXPECT_EQ(fuzzy_walker::core::coalesceSleep(10.010, 10.002, 0.0015, 0.0), 0.0);
  EXPECT_EQ(fuzzy_walker::core::coalesceSleep(10.010, 10.002, 0.0015, std::numeric_limits<double>::infinity()), 0.0);
}
