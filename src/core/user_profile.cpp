#include "fuzzy_walker/core/user_profile.h"

#include <algorithm>
#include <cmath>

namespace fuzzy_walker {
namespace core {

double defaultWidth(double gap_below, double gap_above) {
  double gap = std::numeric_limits<double>::infinity();
  if (gap_below > 0.0) gap = std::min(gap, gap_below);
  if (gap_above > 0.0) gap = std::min(gap, gap_above);
  return std::isfinite(gap) ? gap / 3.0 : 1.0;
}

namespace {
// Fills the widths of three ascending centres.
void fill3(double c0, double c1, double c2, double* w0, double* w1, double* w2) {
  if (*w0 <= 0.0) *w0 = defaultWidth(-1.0, c1 - c0);
  if (*w1 <= 0.0) *w1 = defaultWidth(c1 - c0, c2 - c1);
  if (*w2 <= 0.0) *w2 = defaultWidth(c2 - c1, -1.0);
}
}  // namespace

void fillDefaultWidths(UserProfile* p) {
  if (p->side == Side::Right)  // right arm: right turn < straight < left turn
    fill3(p->angle_right_turn, p->angle_straight, p->angle_left_turn, &p->angle_right_width,
          &p->angle_straight_width, &p->angle_left_width);
  else
    fill3(p->angle_left_turn, p->angle_straight, p->angle_right_turn, &p->angle_left_width,
          &p->angle_straight_width, &p->angle_right_width);
  fill3(p->torque_right_turn, p->torque_straight, p->torque_left_turn, &p->torque_right_width,
        &p->torque_straight_width, &p->torque_left_width);
}

bool paperProfile(int user, UserProfile* out) {
  // Table I: shoulder abduction mean for left, straight and right travel [deg].
  static const double kTable[5][3] = {
      {25.97, 19.64, 15.04}, {25.59, 20.48, 17.81}, {27.97, 18.69, 16.01}, {32.27, 24.02, 22.92}, {39.06, 27.17, 20.34}};
  if (user < 1 || user > 5) return false;
  UserProfile p;
  p.name = "user" + std::to_string(user);
  p.side = Side::Right;
  p.angle_left_turn = kTable[user - 1][0];
  p.angle_straight = kTable[user - 1][1];
  p.angle_right_turn = kTable[user - 1][2];
  fillDefaultWidths(&p);
  *out = p;
  return true;
}

FuzzySystem makeSystem(const UserProfile& p) {
  FuzzySystem f;
  setDefaultSteerTerms(&f);
  f.torque[NEGATIVE] = GaussianTerm{"Negative", p.torque_right_turn, p.torque_right_width};
  f.torque[NEUTRAL] = GaussianTerm{"Neutral", p.torque_straight, p.torque_straight_width};
  f.torque[POSITIVE] = GaussianTerm{"Positive", p.torque_left_turn, p.torque_left_width};
  if (p.side == Side::Right) {
    f.angle[LOW] = GaussianTerm{"Low", p.angle_right_turn, p.angle_right_width};
    f.angle[HIGH] = GaussianTerm{"High", p.angle_left_turn, p.angle_left_width};
    f.rules = paperRules();
  } else {
    f.angle[LOW] = GaussianTerm{"Low", p.angle_left_turn, p.angle_left_width};
    f.angle[HIGH] = GaussianTerm{"High", p.angle_right_turn, p.angle_right_width};
    f.rules = mirrorRules(paperRules());
  }
  f.angle[MIDDLE] = GaussianTerm{"Middle", p.angle_straight, p.angle_straight_width};
  return f;
}

}  // namespace core
}  // namespace fuzzy_walker
