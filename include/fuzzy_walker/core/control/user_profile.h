#pragma once
// Per-participant fuzzy terms (paper Table I for users 1-5) and how they become a FuzzySystem.
#include <string>

#include "fuzzy_walker/core/body/abduction.h"
#include "fuzzy_walker/core/control/fuzzy_engine.h"

namespace fuzzy_walker {
namespace core {

/// One Gaussian term: centre and width (standard deviation); a width of 0 is filled by fillDefaultWidths().
struct Term {
  double center{0.0};
  double width{0.0};
};

/// A participant's profile, named as the FuzzyController's cfg keys and the profile YAML (angle_low_center, ...):
/// - abduction of the working arm [deg], Low < Middle < High: for a right arm Low is the posture of a right turn
///   and High of a left turn; for a left arm the other way round (abduction rises towards the impaired side);
/// - handle torque [N m, positive counter-clockwise]: Negative is the right-turn torque and Positive the
///   left-turn torque, for either arm.
struct UserProfile {
  std::string name;
  Side side{Side::Right};
  Term angle_low, angle_middle, angle_high;
  Term torque_negative{-4.0, 0.0}, torque_neutral{1.0, 0.0}, torque_positive{6.0, 0.0};  // the paper's, user 5
};

/// The direction of travel ('L', 'S' or 'R', Table I's columns) that an angle term stands for, with this arm.
char angleTermDirection(Side side, AngleTerm term);

/// Width rule used when a profile leaves a width at 0: a third of the gap to the nearest neighbouring centre,
/// so a term's membership at its neighbour's centre is exp(-4.5) ~ 0.011.
double defaultWidth(double gap_below, double gap_above);
/// Fills zero widths with defaultWidth().
void fillDefaultWidths(UserProfile* p);

/// Table I of the paper (users 1-5, right arms): the mean angles per direction as the angle terms, the paper's
/// torque centres -4 / 1 / 6 N m (user 5's). Returns false for a user outside 1..5.
bool paperProfile(int user, UserProfile* out);
/// The mirror image of a participant: the other working arm with the same terms. The terms keep their values:
/// the left arm's High (its right-turn posture) is the right arm's High (its left-turn posture); only which turn
/// each term means, and so the rule table, mirrors.
UserProfile mirrored(const UserProfile& p);

/// Builds the FIS: the profile's terms, the default steering terms, and the paper's rule table (mirrored for a
/// left arm).
FuzzySystem makeSystem(const UserProfile& p);

}  // namespace core
}  // namespace fuzzy_walker
