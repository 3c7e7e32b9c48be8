#include "fuzzy_walker/core/control/user_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fuzzy_walker {
namespace core {

char angleTermDirection(Side side, AngleTerm term) {
  if (term == MIDDLE) return 'S';
  const bool low = term == LOW;
  return (side == Side::Right) == low ? 'R' : 'L';
}

double defaultWidth(double gap_below, double gap_above) {
  double gap = std::numeric_limits<double>::infinity();
  if (gap_below > 0.0) gap = std::min(gap, gap_below);
  if (gap_above > 0.0) gap = std::min(gap, gap_above);
  return std::isfinite(gap) ? gap / 3.0 : 1.0;
}

namespace {
// Fills the zero widths of three ascending terms.
void fill3(Term* lo, Term* mid, Term* hi) {
  if (lo->width <= 0.0) lo->width = defaultWidth(-1.0, mid->center - lo->center);
  if (mid->width <= 0.0) mid->width = defaultWidth(mid->center - lo->center, hi->center - mid->center);
  if (hi->width <= 0.0) hi->width = defaultWidth(hi->center - mid->center, -1.0);
}
}  // namespace

void fillDefaultWidths(UserProfile* p) {
  fill3(&p->angle_low, &p->angle_middle, &p->angle_high);
  fill3(&p->torque_negative, &p->torque_neutral, &p->torque_positive);
}

bool paperProfile(int user, UserProfile* out) {
  // Table I: shoulder abduction mean for left, straight and right travel [deg].
  static const double kTable[5][3] = {
      {25.97, 19.64, 15.04}, {25.59, 20.48, 17.81}, {27.97, 18.69, 16.01}, {32.27, 24.02, 22.92}, {39.06, 27.17, 20.34}};
  if (user < 1 || user > 5) return false;
  UserProfile p;
  p.name = "user" + std::to_string(user);
  p.side = Side::Right;  // the paper's participants steered with the right arm
  p.angle_high.center = kTable[user - 1][0];
  p.angle_middle.center = kTable[user - 1][1];
  p.angle_low.center = kTable[user - 1][2];
  fillDefaultWidths(&p);
  *out = p;
  return true;
}

UserProfile mirrored(const UserProfile& p) {
  UserProfile m = p;
  m.side = p.side == Side::Right ? Side::Left : Side::Right;
  return m;
}

FuzzySystem makeSystem(const UserProfile& p) {
  FuzzySystem f;
  setDefaultSteerTerms(&f);
  f.torque[NEGATIVE] = GaussianTerm{"Negative", p.torque_negative.center, p.torque_negative.width};
  f.torque[NEUTRAL] = GaussianTerm{"Neutral", p.torque_neutral.center, p.torque_neutral.width};
  f.torque[POSITIVE] = GaussianTerm{"Positive", p.torque_positive.center, p.torque_positive.width};
  f.angle[LOW] = GaussianTerm{"Low", p.angle_low.center, p.angle_low.width};
  f.angle[MIDDLE] = GaussianTerm{"Middle", p.angle_middle.center, p.angle_middle.width};
  f.angle[HIGH] = GaussianTerm{"High", p.angle_high.center, p.angle_high.width};
  f.rules = p.side == Side::Right ? paperRules() : mirrorRules(paperRules());
  return f;
}

}  // namespace core
}  // namespace fuzzy_walker
