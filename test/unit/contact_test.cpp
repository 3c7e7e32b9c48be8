#include <gtest/gtest.h>

#include <cmath>

#include "fuzzy_walker/core/ft/contact.h"

using namespace fuzzy_walker::core;

namespace {
constexpr double kDt = 0.001;  // [s] the F/T rate of the walker: 1 kHz

// holds the handle with a steady push and lean for `seconds`, from t
double holdFor(ContactDetector& c, double t, double seconds, double push = 16.0, double load = 15.0) {
  for (; seconds > 0; seconds -= kDt, t += kDt) c.update(push, load, t);
  return t;
}
}  // namespace

TEST(Contact, StartsReleasedAndHoldsAfterTheHoldTime) {
  ContactDetector c;
  EXPECT_EQ(c.state(), Contact::Released);
  double t = 0.0;
  for (; t < 0.099; t += kDt) EXPECT_EQ(c.update(16.0, 0.0, t), Contact::Released) << t;
  t = holdFor(c, t, 0.01, 16.0, 0.0);
  EXPECT_EQ(c.state(), Contact::Held);
  EXPECT_NEAR(c.effort(), 16.0, 1e-12);
  t = holdFor(c, t, 0.01, 16.0, 15.0);
  EXPECT_NEAR(c.effort(), 16.0 + 0.5 * 15.0, 1e-12);  // half the lean counts
  c.update(16.0, -40.0, t);  // pulling up on the handle adds no effort
  EXPECT_NEAR(c.effort(), 16.0, 1e-12);
}

TEST(Contact, GaitNeverDoubts) {
  // the slowest, lightest pusher of the virtual users: 7.1 N +- 15 % at 0.9 Hz, leaning 15 N +- 20 %, 60 s
  ContactDetector c;
  double t = holdFor(c, 0.0, 0.2, 7.1, 15.0);
  ASSERT_EQ(c.state(), Contact::Held);
  for (; t < 60.0; t += kDt) {
    const double gait = std::sin(2 * M_PI * 0.9 * t);
    ASSERT_EQ(c.update(7.1 * (1 + 0.15 * gait), 15.0 * (1 + 0.2 * std::sin(2 * M_PI * 0.9 * t + 1.0)), t), Contact::Held) << t;
  }
  // and a push alone, without leaning, down to its gait trough of 6 N
  ContactDetector push_only;
  t = holdFor(push_only, 0.0, 0.2, 7.1, 0.0);
  ASSERT_EQ(push_only.state(), Contact::Held);
  for (double u = 0; u < 20.0; u += kDt, t += kDt)
    ASSERT_EQ(push_only.update(7.1 * (1 + 0.15 * std::sin(2 * M_PI * 0.9 * u)), 0.0, t), Contact::Held) << u;
}

TEST(Contact, LettingGoDoubtsAtOnceAndReleasesAfterTheReleaseTime) {
  ContactDetector c;
  double t = holdFor(c, 0.0, 1.0);
  ASSERT_EQ(c.state(), Contact::Held);
  EXPECT_EQ(c.update(0.0, 0.0, t), Contact::Doubtful);  // the very first sample without a hand
  const double released_at = t + c.params().release_time;
  for (t += kDt; t < released_at - 1e-9; t += kDt) EXPECT_EQ(c.update(0.0, 0.0, t), Contact::Doubtful) << t;
  EXPECT_EQ(c.update(0.0, 0.0, t + kDt), Contact::Released);
}

TEST(Contact, AHandOpeningOver50msIsDoubtedByItsFallWithin20ms) {
  ContactDetector c;
  double t = holdFor(c, 0.0, 1.0);
  const double t0 = t;
  double doubted = -1;
  for (int k = 0; k <= 50; ++k, t += kDt) {  // 16 N push + 7.5 N of lean to nothing in 50 ms
    const double f = 1.0 - k / 50.0;
    if (c.update(16.0 * f, 15.0 * f, t) == Contact::Doubtful && doubted < 0) doubted = t - t0;
  }
  ASSERT_GE(doubted, 0.0);
  EXPECT_LT(doubted, 0.02);  // by the rate, while the effort is still 15 N
}

TEST(Contact, EffortBetweenTheThresholdsNeitherFlickersNorHolds) {
  ContactDetector c;
  double t = holdFor(c, 0.0, 0.5, 6.0, 0.0);
  for (int k = 0; k < 1000; ++k, t += kDt) ASSERT_EQ(c.update(6.0 - 1.8 * k / 1000.0, 0.0, t), Contact::Held);  // slowly
  for (int k = 0; k < 2000; ++k, t += kDt)  // 4.2 +- 0.5 N: below hold, above doubt
    EXPECT_EQ(c.update(4.2 + 0.5 * std::sin(k * 0.01), 0.0, t), Contact::Held);
  c.reset();
  for (int k = 0; k < 2000; ++k, t += kDt) EXPECT_EQ(c.update(4.2 + 0.5 * std::sin(k * 0.01), 0.0, t), Contact::Released);
}

TEST(Contact, TheHandComingBackDuringADoubtHoldsAgain) {
  ContactDetector c;
  double t = holdFor(c, 0.0, 1.0);
  c.update(0.0, 0.0, t);  // a blip: doubtful
  t += kDt;
  t = holdFor(c, t, c.params().hold_time + 0.002);
  EXPECT_EQ(c.state(), Contact::Held);
}

TEST(Contact, BadInputIsDoubtNeverHold) {
  ContactDetector c;
  double t = holdFor(c, 0.0, 1.0);
  EXPECT_EQ(c.update(NAN, 15.0, t), Contact::Doubtful);
  EXPECT_EQ(c.update(16.0, INFINITY, t + kDt), Contact::Doubtful);
  ContactDetector stepped;  // the samples' clock set back a minute: judged on the level, no false doubt
  double u = holdFor(stepped, 0.0, 1.0);
  EXPECT_EQ(stepped.update(16.0, 15.0, u - 60.0), Contact::Held);
  holdFor(stepped, u - 60.0 + kDt, 0.5);
  EXPECT_EQ(stepped.state(), Contact::Held);
  EXPECT_EQ(stepped.update(0.0, 0.0, u - 59.0), Contact::Doubtful);  // and a release after it is still seen
  ContactDetector fresh;
  for (int k = 0; k < 1000; ++k) EXPECT_NE(fresh.update(NAN, NAN, k * kDt), Contact::Held);
}

TEST(Contact, RefusesUnusableParameters) {
  ContactDetector c;
  ContactParams p;
  p.doubt_effort = 6.0;  // above hold_effort: no hysteresis
  std::string why;
  EXPECT_FALSE(c.configure(p, &why));
  EXPECT_NE(why.find("doubt_effort"), std::string::npos) << why;
  p = ContactParams();
  p.rate_window = 0.0;
  EXPECT_FALSE(c.configure(p, &why));
  p = ContactParams();
  p.load_weight = NAN;
  EXPECT_FALSE(c.configure(p, &why));
  EXPECT_TRUE(c.configure(ContactParams(), &why));
}

// Records bunched on nearly one stamp (a burst after a stall of the host, or of a simulated clock): a small step
// between two of them is a small fall, not a steep one.
TEST(Contact, BunchedStampsDoNotMakeASmallStepSteep) {
  ContactDetector c;
  double t = holdFor(c, 0.0, 1.0, 8.0, 26.0);  // effort 21 N
  EXPECT_EQ(c.update(7.7, 23.0, t + 1e-6), Contact::Held);  // 1.8 N less, a microsecond later
  EXPECT_EQ(c.update(7.5, 22.0, t + 2e-6), Contact::Held);
  EXPECT_EQ(c.update(6.0, 14.0, t + 3e-6), Contact::Doubtful);  // but 8 N gone within the window is a release
}

// A fall onto the handle is no firmer grip: the load counts only up to max_lean, so the effort of a body lying on
// the bar is that of a lean, and a hand that slips off during the fall (its push gone) is doubted by the fall.
TEST(Contact, AFallOntoTheHandleIsNoFirmerGrip) {
  ContactDetector c;
  double t = holdFor(c, 0.0, 0.5, 16.0, 15.0);
  ASSERT_EQ(c.state(), Contact::Held);
  t = holdFor(c, t, 0.01, 16.0, 600.0);  // the body lands on the bar
  EXPECT_NEAR(c.effort(), 16.0 + 0.5 * ContactParams().max_lean, 1e-12);
  ContactDetector lean;
  holdFor(lean, 0.0, 0.5, 16.0, ContactParams().max_lean);
  EXPECT_DOUBLE_EQ(c.effort(), lean.effort());
  // the hand slips off while the load stays: the push's fall is a fall of the effort
  const Contact after = c.update(0.0, 600.0, t);
  EXPECT_EQ(after, Contact::Doubtful);
  ContactParams bad;
  bad.max_lean = 0.0;
  EXPECT_FALSE(c.configure(bad));
}

// The launch ceiling bounds each contact parameter in the direction that holds sooner or releases later.
TEST(Contact, TheCeilingBoundsEachParameterInItsUnsafeDirection) {
  const ContactParams ceiling;
  EXPECT_EQ(checkCeiling(ceiling, ceiling), "");
  ContactParams safer = ceiling;
  safer.load_weight = 0.3;
  safer.hold_effort = 8.0;
  safer.release_time = 0.05;
  EXPECT_EQ(checkCeiling(safer, ceiling), "");
  struct Case { const char* name; void (*loosen)(ContactParams&); };
  const Case cases[] = {
      {"contact_load_weight", [](ContactParams& x) { x.load_weight += 0.1; }},
      {"contact_max_lean", [](ContactParams& x) { x.max_lean += 10.0; }},
      {"contact_drop_rate", [](ContactParams& x) { x.drop_rate += 10.0; }},
      {"contact_rate_window", [](ContactParams& x) { x.rate_window += 0.01; }},
      {"contact_release_time", [](ContactParams& x) { x.release_time += 0.1; }},
      {"contact_hold_effort", [](ContactParams& x) { x.hold_effort -= 1.0; }},
      {"contact_doubt_effort", [](ContactParams& x) { x.doubt_effort -= 1.0; }},
      {"contact_hold_time", [](ContactParams& x) { x.hold_time -= 0.05; }},
  };
  for (const Case& c : cases) {
    ContactParams q = ceiling;
    c.loosen(q);
    EXPECT_EQ(checkCeiling(q, ceiling).rfind(c.name, 0), 0u) << c.name << ": " << checkCeiling(q, ceiling);
  }
}
