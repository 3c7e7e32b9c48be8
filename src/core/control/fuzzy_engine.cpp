#include "fuzzy_walker/core/control/fuzzy_engine.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <iomanip>
#include <sstream>

namespace fuzzy_walker {
namespace core {
namespace {

double gauss(double x, const GaussianTerm& t) {
  const double d = (x - t.center) / t.width;
  return std::exp(-0.5 * d * d);
}

double clampTo(double x, double lo, double hi) { return std::max(lo, std::min(hi, x)); }

template <std::size_t N>
std::string checkTerms(const std::array<GaussianTerm, N>& terms, const char* what) {
  std::ostringstream why;
  for (std::size_t i = 0; i < N; ++i) {
    const GaussianTerm& t = terms[i];
    if (!std::isfinite(t.center) || !std::isfinite(t.width)) {
      why << what << " term " << t.name << " has a non-finite centre or width";
      return why.str();
    }
    if (t.width <= 0.0) {
      why << what << " term " << t.name << " width must be > 0 (got " << t.width << ")";
      return why.str();
    }
    if (i > 0 && !(terms[i - 1].center < t.center)) {
      why << what << " term " << terms[i - 1].name << " centre (" << terms[i - 1].center << ") must be below "
          << t.name << " centre (" << t.center << ")";
      return why.str();
    }
  }
  return std::string();
}

}  // namespace

std::array<std::array<int, 3>, 3> paperRules() {
  std::array<std::array<int, 3>, 3> r{};
  //            Negative        Neutral        Positive
  r[LOW] = {{SHARP_RIGHT, STRAIGHT, STRAIGHT}};
  r[MIDDLE] = {{GENTLE_RIGHT, STRAIGHT, STRAIGHT}};
  r[HIGH] = {{GENTLE_RIGHT, GENTLE_LEFT, SHARP_LEFT}};
  return r;
}

std::array<std::array<int, 3>, 3> mirrorRules(const std::array<std::array<int, 3>, 3>& rules) {
  std::array<std::array<int, 3>, 3> m{};
  for (int a = 0; a < 3; ++a)
    for (int t = 0; t < 3; ++t) m[a][t] = 4 - rules[a][2 - t];
  return m;
}

void setDefaultSteerTerms(FuzzySystem* fis) {
  const char* names[5] = {"SharpRight", "GentleRight", "Straight", "GentleLeft", "SharpLeft"};
  for (int k = 0; k < 5; ++k) fis->steer[k] = GaussianTerm{names[k], -90.0 + 45.0 * k, 12.0};
  fis->steer_min = -126.0;
  fis->steer_max = 126.0;
  fis->steer_limit = 90.0;
}

const char* steerTermName(int term) {
  static const char* names[5] = {"SharpRight", "GentleRight", "Straight", "GentleLeft", "SharpLeft"};
  return term >= 0 && term < 5 ? names[term] : "?";
}

std::string validate(const FuzzySystem& fis) {
  std::string why = checkTerms(fis.torque, "torque");
  if (why.empty()) why = checkTerms(fis.angle, "angle");
  if (why.empty()) why = checkTerms(fis.steer, "steering");
  if (!why.empty()) return why;
  std::ostringstream w;
  if (!std::isfinite(fis.steer_min) || !std::isfinite(fis.steer_max) || !(fis.steer_min < fis.steer_max)) {
    w << "steering universe [" << fis.steer_min << ", " << fis.steer_max << "] is empty or non-finite";
  } else if (fis.steer[0].center < fis.steer_min || fis.steer[4].center > fis.steer_max) {
    w << "steering term centres must lie inside the universe [" << fis.steer_min << ", " << fis.steer_max << "]";
  } else if (!std::isfinite(fis.steer_limit) || fis.steer_limit <= 0.0 ||
             fis.steer_limit > std::max(-fis.steer_min, fis.steer_max)) {
    w << "steering limit must be in (0, universe bound] (got " << fis.steer_limit << ")";
  } else {
    for (int a = 0; a < 3; ++a)
      for (int t = 0; t < 3; ++t)
        if (fis.rules[a][t] < 0 || fis.rules[a][t] > 4) {
          w << "rule [" << fis.angle[a].name << "][" << fis.torque[t].name << "] = " << fis.rules[a][t]
            << " is not a steering term 0..4";
          return w.str();
        }
  }
  return w.str();
}

bool FuzzyEngine::configure(const FuzzySystem& fis, std::string* error) {
  const std::string why = validate(fis);
  if (!why.empty()) {
    if (error) *error = why;
    return false;
  }
  fis_ = fis;
  for (int i = 0; i < 3; ++i) {
    inv_torque_width_[i] = 1.0 / fis.torque[i].width;
    inv_angle_width_[i] = 1.0 / fis.angle[i].width;
  }
  for (int k = 0; k < 5; ++k) {
    const GaussianTerm& a = fis.steer[k];
    inv_width_[k] = 1.0 / a.width;
    for (int j = 0; j < 5; ++j) {
      const GaussianTerm& b = fis.steer[j];
      // log g_k = log g_j  <=>  (y - c_k) / s_k = +-(y - c_j) / s_j, each a linear equation in y
      for (int r = 0; r < 2; ++r) {
        const double sign = r == 0 ? 1.0 : -1.0;
        const double den = 1.0 / a.width - sign / b.width;
        overtakes_[k][j][r] = false;
        if (j == k || std::fabs(den) <= 1e-12) continue;
        const double y = (a.center / a.width - sign * b.center / b.width) / den;
        root_[k][j][r] = y;
        // d/dy log g = -(y - c) / s^2: j overtakes k where its log-slope is the larger one
        overtakes_[k][j][r] = -(y - b.center) / (b.width * b.width) > -(y - a.center) / (a.width * a.width);
      }
    }
  }
  // Centre order holds for k < j when d/dy log(g_k / g_j), which is linear in y, is negative at both ends of
  // the universe. Their crossing between the centres is root_[k][j][1], where (y - c_k) / s_k = (c_j - y) / s_j.
  centre_ordered_ = true;
  for (int k = 0; k < 5; ++k)
    for (int j = k + 1; j < 5; ++j) {
      const GaussianTerm& a = fis.steer[k];
      const GaussianTerm& b = fis.steer[j];
      auto slope = [&](double y) { return -(y - a.center) / (a.width * a.width) + (y - b.center) / (b.width * b.width); };
      if (!(slope(fis.steer_min) < 0.0 && slope(fis.steer_max) < 0.0)) centre_ordered_ = false;
      const double z = (root_[k][j][1] - a.center) / a.width;
      cross_q_[k][j] = z * z;
    }
  configured_ = true;
  if (error) error->clear();
  return true;
}

namespace {
constexpr double kInactive = 1e-9;  // a term clipped below this cannot move the centroid measurably

// erf(z) and exp(-z^2) for z >= 0 from a table with cubic Hermite interpolation (node derivatives stored,
// so no transcendental call at run time). Step 1/64: interpolation error below 1e-9.
class ErfTable {
 public:
  static const ErfTable& instance() {
    static const ErfTable table;
    return table;
  }
  double gauss(double z) const {  // exp(-z^2)
    const double a = std::fabs(z) * kPerUnit;
    if (a >= kNodes - 1) return 0.0;
    const int i = static_cast<int>(a);
    const double u = a - i, u2 = u * u, u3 = u2 * u;
    const double step = 1.0 / kPerUnit;
    const Node& n0 = nodes_[i];
    const Node& n1 = nodes_[i + 1];
    return (2 * u3 - 3 * u2 + 1) * n0.gauss + (u3 - 2 * u2 + u) * step * n0.dgauss + (-2 * u3 + 3 * u2) * n1.gauss +
           (u3 - u2) * step * n1.dgauss;
  }
  // *erf_out = erf(z), *gauss_out = exp(-z^2), for any finite z
  void eval(double z, double* erf_out, double* gauss_out) const {
    const double sign = z < 0.0 ? -1.0 : 1.0;
    const double a = std::fabs(z) * kPerUnit;
    if (a >= kNodes - 1) {
      *erf_out = sign;
      *gauss_out = 0.0;
      return;
    }
    const int i = static_cast<int>(a);
    const double u = a - i, u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    const double step = 1.0 / kPerUnit;
    const Node& n0 = nodes_[i];
    const Node& n1 = nodes_[i + 1];
    *erf_out = sign * (h00 * n0.erf + h10 * step * n0.derf + h01 * n1.erf + h11 * step * n1.derf);
    *gauss_out = h00 * n0.gauss + h10 * step * n0.dgauss + h01 * n1.gauss + h11 * step * n1.dgauss;
  }

 private:
  static constexpr int kPerUnit = 64;
  static constexpr int kNodes = 6 * kPerUnit + 1;  // erf(6) = 1 - 2e-17
  struct Node {
    double erf, derf, gauss, dgauss;
  };
  ErfTable() {
    for (int i = 0; i < kNodes; ++i) {
      const double z = static_cast<double>(i) / kPerUnit, g = std::exp(-z * z);
      nodes_[i] = Node{std::erf(z), 2.0 / std::sqrt(M_PI) * g, g, -2.0 * z * g};
    }
  }
  Node nodes_[kNodes];
};

struct Moments {
  double area{0.0}, moment{0.0};
};

void addPlateau(double level, double a, double b, Moments* m) {
  m->area += level * (b - a);
  m->moment += level * 0.5 * (b * b - a * a);
}

// Integral of g(y) = exp(-(y-c)^2 / (2 s^2)) and of y g(y) between two points, from erf and exp(-z^2) at
// z = (y - c) / (s sqrt 2) there: area = s sqrt(pi/2) (erf_b - erf_a), moment = c area - s^2 (g_b - g_a).
void addTailBetween(const GaussianTerm& t, double erf_a, double g_a, double erf_b, double g_b, Moments* m) {
  const double area = t.width * std::sqrt(M_PI / 2.0) * (erf_b - erf_a);
  m->area += area;
  m->moment += t.center * area - t.width * t.width * (g_b - g_a);
}

// The same over [a, b], in closed form.
void addTail(const GaussianTerm& t, double inv_width, double a, double b, Moments* m) {
  const double k = inv_width * M_SQRT1_2;
  double erf_a, erf_b, g_a, g_b;
  const ErfTable& table = ErfTable::instance();
  table.eval((a - t.center) * k, &erf_a, &g_a);
  table.eval((b - t.center) * k, &erf_b, &g_b);
  addTailBetween(t, erf_a, g_a, erf_b, g_b, m);
}

// Integral of min(level, g) and of y min(level, g) over [a, b], for a plateau of half-width `half` widths
// around the centre (level = exp(-half^2 / 2)). The plateau's two ends share one table lookup.
void addClipped(const GaussianTerm& t, double inv_width, double level, double half, double a, double b,
                Moments* m) {
  const double p_lo = t.center - t.width * half, p_hi = t.center + t.width * half;
  if (b <= p_lo || a >= p_hi) {  // all on one tail
    addTail(t, inv_width, a, b, m);
    return;
  }
  const double k = inv_width * M_SQRT1_2;
  const ErfTable& table = ErfTable::instance();
  double erf_p, g_p;  // at the plateau's right end; its left end has -erf_p and the same g_p
  table.eval(half * M_SQRT1_2, &erf_p, &g_p);
  if (a < p_lo) {
    double erf_a, g_a;
    table.eval((a - t.center) * k, &erf_a, &g_a);
    addTailBetween(t, erf_a, g_a, -erf_p, g_p, m);
  }
  addPlateau(level, std::max(a, p_lo), std::min(b, p_hi), m);
  if (b > p_hi) {
    double erf_b, g_b;
    table.eval((b - t.center) * k, &erf_b, &g_b);
    addTailBetween(t, erf_p, g_p, erf_b, g_b, m);
  }
}
}  // namespace

// Memberships are exp(-q/2) with q = z^2, and min/max commute with that monotone map, so each steering
// strength s_k comes with its q_k = -2 log s_k for free: the plateau half-width sqrt(q_k) needs no log.
void FuzzyEngine::strengths(double torque, double angle, Result* r, double q_out[5]) const {
  const double t = clampTo(torque, fis_.torque[0].center, fis_.torque[2].center);
  const double a = clampTo(angle, fis_.angle[0].center, fis_.angle[2].center);
  const ErfTable& table = ErfTable::instance();
  double mt[3], ma[3], qt[3], qa[3];
  for (int i = 0; i < 3; ++i) {
    const double zt = (t - fis_.torque[i].center) * inv_torque_width_[i];
    const double za = (a - fis_.angle[i].center) * inv_angle_width_[i];
    qt[i] = zt * zt;
    qa[i] = za * za;
    mt[i] = table.gauss(zt * M_SQRT1_2);
    ma[i] = table.gauss(za * M_SQRT1_2);
  }
  for (int k = 0; k < 5; ++k) {
    r->steer_strength[k] = 0.0;
    q_out[k] = std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double w = std::min(ma[i], mt[j]);
      r->activation[i][j] = w;
      const int k = fis_.rules[i][j];
      r->steer_strength[k] = std::max(r->steer_strength[k], w);
      q_out[k] = std::min(q_out[k], std::max(qa[i], qt[j]));
    }
}

// The aggregated output E(y) = max_k min(s_k, g_k(y)) is a chain of pieces, each either a plateau (the clip
// level s_k) or a Gaussian tail g_k. Sweep left to right: from the current piece, the next event is the
// nearest point where the piece changes kind or another term can rise above it. Which piece follows an
// event is decided by comparing all terms just right of it (in the log domain, so without exp), which also
// settles ties. Each piece is integrated in closed form, so the centroid has no discretisation error.
double FuzzyEngine::defuzzify(const double s[5], const double q[5]) const {
  if (centre_ordered_) return defuzzifyInOrder(s, q);
  const GaussianTerm* t = fis_.steer.data();
  double s_max = 0.0;
  for (int k = 0; k < 5; ++k) s_max = std::max(s_max, s[k]);
  if (!(s_max > kInactive)) return std::numeric_limits<double>::quiet_NaN();
  // Terms clipped a million times below the strongest one move the centroid by < 0.003 deg/s; skip them.
  const double floor = std::max(kInactive, 1e-6 * s_max);
  int act[5], n = 0;
  double lvl[5], lvl2[5], lo[5], hi[5];
  for (int k = 0; k < 5; ++k) {
    if (!(s[k] > floor)) continue;
    act[n++] = k;
    lvl2[k] = q[k];
    lvl[k] = std::sqrt(q[k]);  // plateau half-width, in widths
    lo[k] = t[k].center - t[k].width * lvl[k];
    hi[k] = t[k].center + t[k].width * lvl[k];
    // A plateau narrower than the sweep's resolution (a strength within 1e-20 of 1) is just the peak; left as a
    // plateau, its end would fall inside the event tolerance and the level would run on to the next event.
    if (hi[k] - lo[k] < 1e-9 * (fis_.steer_max - fis_.steer_min)) lo[k] = hi[k] = t[k].center;
  }

  // -2 log h_j(y): the smallest is the largest membership
  auto pick = [&](double y, int* k_out, bool* plateau_out) {
    double best = std::numeric_limits<double>::infinity();
    for (int a = 0; a < n; ++a) {
      const int j = act[a];
      const bool in_plateau = y >= lo[j] && y <= hi[j];
      const double z = (y - t[j].center) * inv_width_[j];
      const double q = in_plateau ? lvl2[j] : z * z;
      if (q < best) {
        best = q;
        *k_out = j;
        *plateau_out = in_plateau && lo[j] < hi[j];
      }
    }
  };

  const double y_end = fis_.steer_max;
  const double span = fis_.steer_max - fis_.steer_min;
  const double eps = 1e-12 * span;
  double y = fis_.steer_min;
  int k = 0;
  bool plateau = false;
  pick(y + 1e-9 * span, &k, &plateau);
  Moments m;
  for (int iter = 0; iter < 64; ++iter) {
    double next = y_end, runner_up = y_end;
    int next_k = k;
    bool decided = true;
    const double y_min = y + eps;
    // Each event knows which piece follows it; only when that is in doubt (a plateau ends, or two events
    // coincide, as equal clip levels often do) are all terms compared.
    auto consider = [&](double yc, int j, bool certain) {
      if (!(yc > y_min)) return;
      if (yc < next) {
        runner_up = next;
        next = yc;
        next_k = j;
        decided = certain;
      } else if (yc < runner_up) {
        runner_up = yc;
      }
    };
    if (plateau) {
      consider(hi[k], k, false);  // own plateau ends
      for (int a = 0; a < n; ++a) {        // a stronger term's rising tail reaches this level
        const int j = act[a];
        if (s[j] > s[k]) consider(t[j].center - t[j].width * lvl[k], j, true);
      }
    } else {
      // at (or within the tolerance of) the peak the tail is already falling; deciding "rising" there would
      // skip the falling tail's events
      const bool rising = y + eps < lo[k];
      if (rising) consider(lo[k], k, true);
      for (int a = 0; a < n; ++a) {
        const int j = act[a];
        if (j == k) continue;
        if (!rising) {  // falling g_k drops to another term's plateau level
          const double yc = t[k].center + t[k].width * lvl[j];
          if (yc >= lo[j] && yc <= hi[j]) consider(yc, j, true);
        }
        for (int r = 0; r < 2; ++r) {
          if (!overtakes_[k][j][r]) continue;
          const double yc = root_[k][j][r];
          if (yc < lo[j] || yc > hi[j]) consider(yc, j, true);  // j is a tail there too
        }
      }
    }
    if (plateau) addPlateau(s[k], y, next, &m);
    else addTail(t[k], inv_width_[k], y, next, &m);
    if (next >= y_end) {
      if (!(m.area > 0.0)) return std::numeric_limits<double>::quiet_NaN();
      return m.moment / m.area;
    }
    y = next;
    if (decided && runner_up - next > 1e-9 * span) {
      k = next_k;
      // The kind follows from where the event lies: with equal clip levels, a term's tail can reach another's
      // level exactly where its own plateau starts.
      plateau = lo[k] < hi[k] && y >= lo[k] - 1e-9 * span && y < hi[k] - 1e-9 * span;
    } else {
      pick(y + 1e-9 * span, &k, &plateau);
    }
  }
  ++fallbacks_;
  return defuzzifyNumeric(s);
}

// With centre order (see configure), f_k = min(s_k, g_k) and f_j, k < j, swap the lead at most once, from k
// to j, moving right: so each term leads on one interval, the terms come in centre order, and the interval of
// k ends at the nearest of its switch points with the terms right of it (and starts at the farthest switch with
// those left of it). A switch is where the unclipped curves cross if both are below their clip levels there;
// otherwise it is where the stronger term's rising or falling tail meets the weaker one's level.
double FuzzyEngine::defuzzifyInOrder(const double s[5], const double q[5]) const {
  const GaussianTerm* t = fis_.steer.data();
  double s_max = 0.0;
  for (int k = 0; k < 5; ++k) s_max = std::max(s_max, s[k]);
  if (!(s_max > kInactive)) return std::numeric_limits<double>::quiet_NaN();
  const double floor = std::max(kInactive, 1e-6 * s_max);  // as in the sweep
  int act[5], n = 0;
  double half[5], left[5], right[5];
  for (int k = 0; k < 5; ++k) {
    if (!(s[k] > floor)) continue;
    act[n++] = k;
    half[k] = std::sqrt(q[k]);  // plateau half-width, in widths
    left[k] = fis_.steer_min;
    right[k] = fis_.steer_max;
  }
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const int k = act[a], j = act[b];
      double x;
      if (cross_q_[k][j] >= q[k] && cross_q_[k][j] >= q[j]) x = root_[k][j][1];  // both tails
      else if (q[k] >= q[j]) x = t[j].center - t[j].width * half[k];               // j rises to k's level
      else x = t[k].center + t[k].width * half[j];                                // k falls to j's level
      right[k] = std::min(right[k], x);
      left[j] = std::max(left[j], x);
    }
  Moments m;
  for (int a = 0; a < n; ++a) {
    const int k = act[a];
    const double lo_y = left[k], hi_y = right[k];
    if (!(lo_y < hi_y)) continue;  // never leads
    addClipped(t[k], inv_width_[k], s[k], half[k], lo_y, hi_y, &m);
  }
  if (!(m.area > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return m.moment / m.area;
}

// Midpoint rule on a fine grid: only reached if the sweep above failed to close, which the tests check never happens.
double FuzzyEngine::defuzzifyNumeric(const double s[5]) const {
  const int n = 20000;
  const double h = (fis_.steer_max - fis_.steer_min) / n;
  double num = 0.0, den = 0.0;
  for (int i = 0; i < n; ++i) {
    const double y = fis_.steer_min + (i + 0.5) * h;
    double e = 0.0;
    for (int k = 0; k < 5; ++k) e = std::max(e, std::min(s[k], gauss(y, fis_.steer[k])));
    num += e * y;
    den += e;
  }
  return den > 0.0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}

double FuzzyEngine::centroid(double torque_nm, double angle_deg) const {
  if (!configured_ || !std::isfinite(torque_nm) || !std::isfinite(angle_deg))
    return std::numeric_limits<double>::quiet_NaN();
  Result r;
  double q[5];
  strengths(torque_nm, angle_deg, &r, q);
  return defuzzify(r.steer_strength, q);
}

FuzzyEngine::Result FuzzyEngine::infer(double torque_nm, double angle_deg) const {
  Result r;
  if (!configured_ || !std::isfinite(torque_nm) || !std::isfinite(angle_deg)) return r;
  double q[5];
  strengths(torque_nm, angle_deg, &r, q);
  const double c = defuzzify(r.steer_strength, q);
  // Inputs are clamped to the term centres, so some rule always fires; a non-finite centroid would need
  // every membership to underflow, and then straight ahead is the safe answer.
  if (!std::isfinite(c)) return r;
  r.turn_rate_dps = clampTo(c, -fis_.steer_limit, fis_.steer_limit);
  r.valid = true;
  return r;
}

std::string FuzzyEngine::toFll(int centroid_resolution) const {
  std::ostringstream o;
  o << std::setprecision(17);
  o << "Engine: fuzzy_walker\n";
  o << "description: fuzzy_walker steering FIS (exported by fuzzy_walker)\n";
  auto input = [&](const char* name, const std::array<GaussianTerm, 3>& terms) {
    o << "InputVariable: " << name << "\n  enabled: true\n  range: " << terms[0].center << " " << terms[2].center
      << "\n  lock-range: true\n";
    for (const GaussianTerm& t : terms) o << "  term: " << t.name << " Gaussian " << t.center << " " << t.width << "\n";
  };
  input("torque", fis_.torque);
  input("angle", fis_.angle);
  o << "OutputVariable: steering\n  enabled: true\n  range: " << fis_.steer_min << " " << fis_.steer_max
    << "\n  lock-range: false\n  aggregation: Maximum\n  defuzzifier: Centroid " << centroid_resolution
    << "\n  default: nan\n  lock-previous: false\n";
  for (const GaussianTerm& t : fis_.steer) o << "  term: " << t.name << " Gaussian " << t.center << " " << t.width << "\n";
  o << "RuleBlock: steering_rules\n  enabled: true\n  conjunction: Minimum\n  disjunction: Maximum\n"
    << "  implication: Minimum\n  activation: General\n";
  for (int a = 0; a < 3; ++a)
    for (int t = 0; t < 3; ++t)
      o << "  rule: if angle is " << fis_.angle[a].name << " and torque is " << fis_.torque[t].name
        << " then steering is " << fis_.steer[fis_.rules[a][t]].name << "\n";
  return o.str();
}

}  // namespace core
}  // namespace fuzzy_walker
