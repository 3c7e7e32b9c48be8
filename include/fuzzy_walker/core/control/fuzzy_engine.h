#pragma once
// Mamdani fuzzy steering (paper, "Fuzzy Control"): inputs handle torque [N m] and shoulder abduction [deg],
// output turn rate [deg/s]. Gaussian terms, min AND, min implication, max aggregation, centroid.
#include <array>
#include <string>
#include <vector>

namespace fuzzy_walker {
namespace core {

struct GaussianTerm {
  std::string name;
  double center{0.0};
  double width{1.0};  // standard deviation, same unit as the variable
};

enum TorqueTerm { NEGATIVE = 0, NEUTRAL = 1, POSITIVE = 2 };
enum AngleTerm { LOW = 0, MIDDLE = 1, HIGH = 2 };
enum SteerTerm { SHARP_RIGHT = 0, GENTLE_RIGHT = 1, STRAIGHT = 2, GENTLE_LEFT = 3, SHARP_LEFT = 4 };

/// The whole fuzzy inference system as data. Input values are clamped to [first centre, last centre] of
/// their terms, so an input beyond the outermost term counts fully as that term (and memberships never
/// underflow to an all-zero rule base).
struct FuzzySystem {
  std::array<GaussianTerm, 3> torque;  // Negative, Neutral, Positive [N m]
  std::array<GaussianTerm, 3> angle;   // Low, Middle, High [deg]
  std::array<GaussianTerm, 5> steer;   // Sharp Right .. Sharp Left [deg/s], REP-103: positive = left (CCW)
  double steer_min{-126.0};            // output universe [deg/s]
  double steer_max{126.0};
  double steer_limit{90.0};            // the defuzzified value is clamped to +-steer_limit [deg/s]
  /// rules[angle term][torque term] = steer term.
  std::array<std::array<int, 3>, 3> rules{};
};

/// The paper's "Fuzzy Control Rules" table (right working arm).
std::array<std::array<int, 3>, 3> paperRules();
/// Mirror of a rule table for the other arm: swap Negative/Positive and left/right steering.
std::array<std::array<int, 3>, 3> mirrorRules(const std::array<std::array<int, 3>, 3>& rules);
/// Default steering terms (centres -90, -45, 0, 45, 90 deg/s, width 12) and universe +-126.
void setDefaultSteerTerms(FuzzySystem* fis);

/// Empty when consistent, else the first problem found: non-finite values, widths <= 0, centres not
/// strictly increasing (Low < Middle < High, Negative < Neutral < Positive, Sharp Right < ... < Sharp Left),
/// steering centres outside the universe, a limit outside (0, universe], or a rule outside 0..4.
std::string validate(const FuzzySystem& fis);

const char* steerTermName(int term);

class FuzzyEngine {
 public:
  struct Result {
    bool valid{false};       // false for a non-finite input (output is then 0)
    double turn_rate_dps{0.0};
    double activation[3][3]{};  // rule firing strengths [angle][torque]
    double steer_strength[5]{}; // aggregated strength per steering term
  };

  FuzzyEngine() = default;
  /// Loads a system; refuses an invalid one (the previous system stays) and says why in *error.
  bool configure(const FuzzySystem& fis, std::string* error = nullptr);
  bool configured() const { return configured_; }
  const FuzzySystem& system() const { return fis_; }
  /// Number of inferences that needed the numeric fallback (the sweep did not close); expected to stay 0.
  unsigned long fallbackCount() const { return fallbacks_; }
  /// True when every pair of steering terms keeps its order on the output universe (the ratio g_k / g_j of the
  /// left term to the right one falls monotonically there; always so for equal widths). Then the aggregate is
  /// each term in turn, in centre order, and the centroid takes the direct path; otherwise the general sweep.
  bool centreOrdered() const { return centre_ordered_; }

  Result infer(double torque_nm, double angle_deg) const;
  /// Centroid only, without the clamp to +-steer_limit (used to compare with other engines).
  double centroid(double torque_nm, double angle_deg) const;

  /// The system as fuzzylite FLL text (inputs lock-range so fuzzylite clamps them the same way).
  std::string toFll(int centroid_resolution = 10000) const;

 private:
  void strengths(double torque, double angle, Result* r, double q[5]) const;
  double defuzzify(const double strength[5], const double q[5]) const;
  double defuzzifyInOrder(const double strength[5], const double q[5]) const;
  double defuzzifyNumeric(const double strength[5]) const;

  bool configured_{false};
  FuzzySystem fis_;
  // Where the raw Gaussians g_k and g_j cross (independent of the rule strengths, so computed once):
  // root_[k][j][r], with overtakes_[k][j][r] true when the root exists and g_j rises above g_k there, moving right.
  double root_[5][5][2]{};
  bool overtakes_[5][5][2]{};
  double inv_width_[5]{}, inv_torque_width_[3]{}, inv_angle_width_[3]{};  // divisions are slow on the hot path
  // For terms k < j: q = -2 log g where the unclipped g_k and g_j cross between their centres (root_[k][j][1]),
  // so the centre-order path compares it with the clip levels' q without exp or log.
  bool centre_ordered_{false};
  double cross_q_[5][5]{};
  mutable unsigned long fallbacks_{0};
};

}  // namespace core
}  // namespace fuzzy_walker
