// The core's left/straight/right decision for a paper user, plus the admittance response to a push.
// ROS-free: what the fuzzy law decides for the paper users' Table I postures, a quick look at the core without ROS.
#include <cstdio>
#include <cstdlib>

#include "fuzzy_walker/core/control/admittance.h"
#include "fuzzy_walker/core/filters.h"
#include "fuzzy_walker/core/control/fuzzy_engine.h"
#include "fuzzy_walker/core/control/user_profile.h"

using namespace fuzzy_walker::core;

int main(int argc, char** argv) {
  const int user = argc > 1 ? std::atoi(argv[1]) : 5;
  UserProfile p;
  if (!paperProfile(user, &p)) {
    std::fprintf(stderr, "decision_demo: user must be 1..5\n");
    return 2;
  }
  FuzzyEngine engine;
  std::string error;
  if (!engine.configure(makeSystem(p), &error)) {
    std::fprintf(stderr, "decision_demo: %s\n", error.c_str());
    return 1;
  }
  // a right arm (Table I): High is the left-turn posture, Low the right-turn one
  std::printf("fuzzy_walker core demo, %s (Table I): angle L/S/R = %.2f / %.2f / %.2f deg, torque -4/1/6 N m\n",
              p.name.c_str(), p.angle_high.center, p.angle_middle.center, p.angle_low.center);
  struct Case { const char* intent; double torque, angle; };
  const Case cases[] = {{"turn left", p.torque_positive.center, p.angle_high.center},
                        {"gentle left", p.torque_neutral.center, p.angle_high.center},
                        {"straight", p.torque_neutral.center, p.angle_middle.center},
                        {"straight, push torque", p.torque_positive.center, p.angle_middle.center},
                        {"gentle right", p.torque_negative.center, p.angle_middle.center},
                        {"turn right", p.torque_negative.center, p.angle_low.center}};
  std::printf("%-24s %10s %10s %12s  %s\n", "intent", "torque", "angle", "turn rate", "decision");
  int failures = 0;
  for (const Case& c : cases) {
    const FuzzyEngine::Result r = engine.infer(c.torque, c.angle);
    const char* decision = r.turn_rate_dps > 10.0 ? "LEFT" : (r.turn_rate_dps < -10.0 ? "RIGHT" : "STRAIGHT");
    std::printf("%-24s %7.2f Nm %6.2f deg %7.1f deg/s  %s\n", c.intent, c.torque, c.angle, r.turn_rate_dps, decision);
    if (!r.valid) ++failures;
  }
  Admittance linear(AdmittanceParams{2.0, 16.0, 32.0});
  MovingAverage smooth(60);
  std::printf("\nlinear admittance, 20 N push from rest (dt = 20 ms):\n");
  for (int i = 1; i <= 100; ++i) {
    const double v = linear.step(20.0, 0.02);
    smooth.add(v);
    if (i % 20 == 0) std::printf("  t = %.1f s  v = %.3f m/s  (moving average %.3f)\n", i * 0.02, v, smooth.value());
  }
  return failures == 0 ? 0 : 1;
}
