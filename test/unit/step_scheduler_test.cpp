#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "fuzzy_walker/core/safety/supervisor.h"
#include "fuzzy_walker/core/step_scheduler.h"

using fuzzy_walker::core::ArmRequest;
using fuzzy_walker::core::Contact;
using fuzzy_walker::core::SafetyOutput;
using fuzzy_walker::core::SafetyInputs;
using fuzzy_walker::core::SafetyParams;
using fuzzy_walker::core::SafetyRule;
using fuzzy_walker::core::SafetySupervisor;
using fuzzy_walker::core::StallClock;
using fuzzy_walker::core::StepScheduler;

namespace {
constexpr double kRate = 50.0, kPeriod = 1.0 / kRate;  // [Hz], [s]
}

TEST(StepScheduler, PerPeriodStepsOnTheSampleNearestEachInstant) {
  StepScheduler s(kRate, StepScheduler::Mode::PerPeriod);
  int steps = 0;
  double last = -1;
  for (int k = 0; k < 1000; ++k) {  // 1 kHz of samples for 1 s
    const double t = 0.001 * k;
    if (s.onSample(t)) {
      const double dt = s.step(t);
      if (last >= 0) {
        EXPECT_NEAR(t - last, kPeriod, 0.0011);
        EXPECT_NEAR(dt, t - last, 1e-12);
      }
      last = t;
      ++steps;
    }
    EXPECT_FALSE(s.onTimer(t + 0.0005));  // samples flow: the watchdog stays quiet
  }
  EXPECT_NEAR(steps, 50, 1);
}

namespace {
// Per-period steps over `seconds` of samples every `interval` [s] with a uniform jitter of +-`jitter` [s]
// (deterministic): the time between consecutive steps, from the `settle`-th step on.
std::vector<double> stepIntervals(double interval, double jitter, double seconds, int settle = 50) {
  StepScheduler s(kRate, StepScheduler::Mode::PerPeriod);
  std::vector<double> gaps;
  unsigned state = 12345u;
  double last = -1;
  int steps = 0;
  for (long k = 0; k * interval < seconds; ++k) {
    state = state * 1664525u + 1013904223u;  // an LCG: the same jitter on every run
    const double t = k * interval + jitter * (2.0 * (state >> 8) / 16777216.0 - 1.0);
    if (!s.onSample(t)) continue;
    s.step(t);
    if (++steps > settle) gaps.push_back(t - last);
    last = t;
  }
  return gaps;
}
}  // namespace

// A sensor whose clock runs 200 ppm slow against this one walks its samples through the edge of the window that
// picks each step's sample (every 50 s at 100 Hz); with the instants fixed on this clock, every crossing makes
// steps come a sample interval early or late for as long as the jitter spans the edge.
TEST(StepScheduler, PerPeriodInstantsFollowADriftingSampleClock) {
  const std::vector<double> gaps = stepIntervals(0.01 * 1.0002, 0.0004, 300.0);
  ASSERT_GT(gaps.size(), 14000u);
  int irregular = 0;
  for (double g : gaps) irregular += std::fabs(g - kPeriod) > 0.004;
  EXPECT_EQ(irregular, 0);
  // two samples a step: the steps keep the samples' rate, 50 Hz on the sensor's clock
  double sum = 0;
  for (double g : gaps) sum += g;
  EXPECT_NEAR(sum / gaps.size(), 0.02 * 1.0002, 2e-6);
}

// Rates that are not commensurate (70 Hz samples): the pull toward the samples does not move the output rate.
TEST(StepScheduler, PerPeriodKeepsItsRateOverSamplesOfAnotherRate) {
  const std::vector<double> gaps = stepIntervals(1.0 / 70.0, 0.0004, 200.0);
  double sum = 0;
  for (double g : gaps) {
    sum += g;
    EXPECT_GT(g, kPeriod - 1.0 / 70.0 - 0.001);  // a step is at most one sample interval early or late
    EXPECT_LT(g, kPeriod + 1.0 / 70.0 + 0.001);
  }
  EXPECT_NEAR(sum / gaps.size(), kPeriod, 2e-5);
}

// A sample time that is not finite is ignored: it neither steps nor hides the samples' stop from the watchdog,
// and a step at such a time changes nothing.
TEST(StepScheduler, ATimeThatIsNotFiniteIsIgnored) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  StepScheduler s(kRate, StepScheduler::Mode::PerPeriod);
  ASSERT_TRUE(s.onSample(0.0));
  s.step(0.0);
  EXPECT_FALSE(s.onSample(nan));
  EXPECT_FALSE(s.onSample(inf));
  EXPECT_FALSE(s.onSample(-inf));
  EXPECT_DOUBLE_EQ(s.step(nan), 0.0);
  EXPECT_DOUBLE_EQ(s.step(inf), 0.0);
  EXPECT_TRUE(s.onTimer(0.021));             // samples stopped at 0: the watchdog steps a period later
  EXPECT_NEAR(s.step(0.021), 0.021, 1e-12);  // dt from the last real step
  StepScheduler e(kRate, StepScheduler::Mode::EverySample);
  EXPECT_FALSE(e.onSample(nan));
  EXPECT_TRUE(e.onSample(1.0));
}

TEST(StepScheduler, EverySampleStepsOnEachArrival) {
  StepScheduler s(kRate, StepScheduler::Mode::EverySample);
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(s.onSample(0.02 * k));
}

TEST(StepScheduler, WatchdogStepsAtTheNominalRateOnceSamplesStop) {
  StepScheduler s(kRate, StepScheduler::Mode::PerPeriod);
  ASSERT_TRUE(s.onSample(0.0));
  s.step(0.0);
  EXPECT_FALSE(s.onTimer(0.015));  // within a period of the last sample
  int steps = 0;
  double last = 0.0;
  for (int k = 1; k <= 51; ++k) {  // timer ticks every period; samples stopped after t = 0
    const double t = kPeriod * k + 1e-6;
    if (s.onTimer(t)) {
      EXPECT_NEAR(s.step(t), t - last, 1e-9);  // the real time since the last step: one period from the 2nd on
      last = t;
      ++steps;
    }
  }
  EXPECT_EQ(steps, 51);
}

TEST(StepScheduler, DtIsClampedAndTheClockGoingBackRestarts) {
  StepScheduler s(kRate, StepScheduler::Mode::EverySample, 0.1);
  EXPECT_DOUBLE_EQ(s.step(10.0), kPeriod);  // the first step: one period
  EXPECT_DOUBLE_EQ(s.step(10.5), 0.1);      // a 0.5 s stall is given 0.1 s
  EXPECT_TRUE(s.onTimer(3.0));              // the clock went back 7.5 s: step at once
  EXPECT_DOUBLE_EQ(s.step(3.0), kPeriod);
  EXPECT_NEAR(s.step(3.01), 0.01, 1e-12);
}

TEST(StallClock, CountsOnlyTheGapsBeyondTheExpectedOne) {
  StallClock c(0.04);
  EXPECT_DOUBLE_EQ(c.onCallback(1.0), 0.0);
  for (int k = 1; k <= 50; ++k) EXPECT_DOUBLE_EQ(c.onCallback(1.0 + 0.02 * k), 0.0);  // a 50 Hz timer: no stall
  const double mark = c.onCallback(2.0);  // a sample arrives
  EXPECT_NEAR(c.onCallback(2.15), 0.11, 1e-12);  // the stage did not run for 150 ms: 110 ms beyond 40 ms
  EXPECT_NEAR(c.since(mark), 0.11, 1e-12);
  EXPECT_NEAR(c.onCallback(2.16), 0.11, 1e-12);  // running again: the total holds
  EXPECT_DOUBLE_EQ(c.since(c.onCallback(2.17)), 0.0);
  EXPECT_NEAR(c.onCallback(1.0), 0.11, 1e-12);  // the clock went back: no stall, and none from it later
  EXPECT_NEAR(c.onCallback(1.02), 0.11, 1e-12);
}

// The supervisor's use of it (safety_supervisor.cpp): a step's lateness is the stall since the handle sample
// arrived. A stall of the stage up to one control period is not the sensor's fault, a longer one is a fault of its
// own (it disarms); a sensor that stops while the stage runs is stale one timeout after its last sample.
TEST(StallClock, SupervisorForgivesAShortStallNotALongOneNorASilentSensor) {
  const double period = 1.0 / 50.0;
  SafetyParams p;
  auto rig = [&](SafetySupervisor* sup, StallClock* c, SafetyInputs* in) {
    std::string why;
    ASSERT_TRUE(sup->configure(p, &why)) << why;
    in->require_base = false;
    in->ft_healthy = in->vision_valid = in->tared = true;
    in->push_force = 0.0;
    in->contact = Contact::Released;
    in->now = in->cmd_time = in->handle_time = in->ft_healthy_time = in->vision_time = 0.0;
    ASSERT_TRUE(sup->arm(*in, ArmRequest{true, "", true, ""}, &why)) << why;
    in->contact = Contact::Held;
    in->push_force = 20.0;
    in->cmd_linear = 0.3;
    c->onCallback(0.0);
  };
  SafetySupervisor sup(period);
  StallClock c(2.0 * period);
  SafetyInputs in;
  rig(&sup, &c, &in);
  double mark = 0.0;
  auto sample = [&](double t) {
    mark = c.onCallback(t);
    in.handle_time = in.ft_healthy_time = in.vision_time = t;
  };
  auto command = [&](double t) {
    in.now = in.cmd_time = t;
    c.onCallback(t);
    in.lateness = c.since(mark);
    return sup.step(in, period).rule;
  };
  for (int k = 0; k <= 100; ++k) {
    sample(0.01 * k);
    if (k % 2 == 0) {
      EXPECT_EQ(command(0.01 * k), SafetyRule::Ok) << k;
    }
  }
  // the sensor is quiet for 50 ms while the stage runs, then the process stalls 58 ms (18 ms beyond the expected
  // gap, less than a period): the 108 ms old sample is fresh on the stage's own time, and the walker stays armed
  for (double t = 1.02; t <= 1.05 + 1e-9; t += 0.01) EXPECT_EQ(command(t), SafetyRule::Ok);
  EXPECT_EQ(command(1.108), SafetyRule::Ok);
  EXPECT_TRUE(sup.armed());
  sample(1.108);
  // the sensor then falls silent while the stage runs: stale one timeout (0.1 s) after its last sample
  SafetyRule r = SafetyRule::Ok;
  double t = 1.108;
  while (r == SafetyRule::Ok && t < 2.0) r = command(t += 0.02);
  EXPECT_EQ(r, SafetyRule::FtStale);
  EXPECT_NEAR(t - 1.108, p.ft_timeout, 0.021);

  // a 200 ms stall of the process: the first callback to run is the controller's command; it disarms
  SafetySupervisor again(period);
  StallClock c2(2.0 * period);
  SafetyInputs in2;
  rig(&again, &c2, &in2);
  double mark2 = 0.0;
  for (int k = 0; k <= 100; ++k) {
    mark2 = c2.onCallback(0.01 * k);
    in2.handle_time = in2.ft_healthy_time = in2.vision_time = in2.now = in2.cmd_time = 0.01 * k;
    in2.lateness = c2.since(mark2);
    EXPECT_EQ(again.step(in2, period).rule, SafetyRule::Ok);
  }
  in2.now = in2.cmd_time = 1.2;
  c2.onCallback(1.2);
  in2.lateness = c2.since(mark2);
  const SafetyOutput out = again.step(in2, period);
  EXPECT_FALSE(out.armed);
  EXPECT_NE(out.latched.find("stall"), std::string::npos) << out.latched;
}
