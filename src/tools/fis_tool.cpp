// Exports a user's steering FIS as fuzzylite FLL, or evaluates it on (torque, angle) pairs read from stdin.
// Used by the oracle tests that compare this engine with fuzzylite and scikit-fuzzy.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "fuzzy_walker/core/control/fuzzy_engine.h"
#include "fuzzy_walker/core/control/user_profile.h"

using namespace fuzzy_walker::core;

static int usage() {
  std::fprintf(stderr,
               "usage: fis_tool fll|eval --user N [--side right|left] [--fll-resolution R]\n"
               "  fll   print the FIS as fuzzylite FLL\n"
               "  eval  read 'torque angle' lines on stdin, print the unclamped centroid [deg/s] per line\n");
  return 2;
}

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string mode = argv[1];
  int user = 5, fll_resolution = 10000;
  Side side = Side::Right;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--user") user = std::atoi(value.c_str());
    else if (key == "--fll-resolution") fll_resolution = std::atoi(value.c_str());
    else if (key == "--side") {
      if (!parseSide(value, &side)) return usage();
    } else return usage();
  }
  UserProfile profile;
  if (!paperProfile(user, &profile)) {
    std::fprintf(stderr, "fis_tool: user must be 1..5 (got %d)\n", user);
    return 2;
  }
  if (side == Side::Left) profile = mirrored(profile);  // the mirror image, for testing the mirrored rule base
  FuzzyEngine engine;
  std::string error;
  if (!engine.configure(makeSystem(profile), &error)) {
    std::fprintf(stderr, "fis_tool: %s\n", error.c_str());
    return 1;
  }
  if (mode == "fll") {
    std::cout << engine.toFll(fll_resolution);
    return 0;
  }
  if (mode != "eval") return usage();
  double torque, angle;
  while (std::cin >> torque >> angle) std::printf("%.9f\n", engine.centroid(torque, angle));
  return 0;
}
