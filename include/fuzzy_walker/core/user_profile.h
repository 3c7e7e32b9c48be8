#pragma once
// Per-participant fuzzy thresholds (paper Table I for users 1-5) and how they become a FuzzySystem.
#include <string>

#include "fuzzy_walker/core/abduction.h"
#include "fuzzy_walker/core/fuzzy_engine.h"

namespace fuzzy_walker {
namespace core {

/// Calibrated means, keyed by the direction of travel. Widths are Gaussian standard deviations.
struct UserProfile {
  std::string name;
  Side side{Side::Right};
  // shoulder abduction of the working arm [deg]
  double angle_left_turn{0}, angle_straight{0}, angle_right_turn{0};
  double angle_left_width{0}, angle_straight_width{0}, angle_right_width{0};
  // handle torque [N m], positive = counter-clockwise (left) seen from above
  double torque_left_turn{6.0}, torque_straight{1.0}, torque_right_turn{-4.0};
  double torque_left_width{0}, torque_straight_width{0}, torque_right_width{0};
};

/// Width rule used when a profile leaves a width at 0: a third of the gap to the nearest neighbouring centre,
/// so a term's membership at its neighbour's centre is exp(-4.5) ~ 0.011.
double defaultWidth(double gap_below, double gap_above);
/// Fills zero widths with defaultWidth().
void fillDefaultWidths(UserProfile* p);

/// Table I of the paper (users 1-5): mean angles for L/S/R, torque centres -4/1/6 N m (user 5's values).
/// Returns false for a user outside 1..5.
bool paperProfile(int user, UserProfile* out);

/// Builds the FIS: for the right arm High = left-turn angle and the paper's rule table; for the left arm
/// High = right-turn angle and the mirrored rule table. Torque terms are Negative = right-turn torque.
FuzzySystem makeSystem(const UserProfile& p);

}  // namespace core
}  // namespace fuzzy_walker
