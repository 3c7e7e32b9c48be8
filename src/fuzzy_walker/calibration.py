"""A profile, the fuzzy controller's terms for one participant, from an Experiment-1 analysis (analysis.analyse).

By one of two width rules:
- "paper": the angle and sensor-torque means per label become the fuzzy terms' centres, widths a third of
  the gap to the nearest neighbouring centre (the rule config/users/*.yaml follow);
- "spread": the same centres, but each pair of neighbouring terms crosses where the two labelled
  Experiment-1 distributions (Gaussian fits of the unsmoothed inputs, as the controller reads them) are
  equally likely, and never nearer the middle term than MIN_SEPARATION of its sd; a turn mean too near
  that crossover moves out, so the outer term is at least as wide as Middle. So a user whose straight-walking
  abduction spreads widely gets a wide Middle term, not one that hands the straight walking to High;
and with one of two torque inputs:
- "sensor": the sensor's yaw torque, centred on the Experiment-1 means (the paper);
- "grip": the working hand's own torque about its grip. Under the conventional controller the wrist
  counters the push all the time, so the straight-walking grip torque is about -(r x F), not zero; a
  relaxed hand under the fuzzy controller gives zero. So Neutral is centred on 0 and Negative / Positive on
  the deliberate twist: the turn segments' mean minus the straight segments' mean.
A direction whose mean does not separate from straight walking on one input (a turn posture on the wrong side
of the straight one, or terms narrower than the controller accepts) gets an unused term on that input: one
that straight walking and that direction's own samples never prefer to Middle (UNUSED_Z sds of Middle away), so
that direction steers by the other input alone; the profile's `notes` say which and why. A recording is refused
(analysis.AnalysisError, saying why) only when a direction has no samples, or separates on neither input, or
neither turn separates on the same input.

Units: deg, N m.
"""
import math

import numpy as np

from fuzzy_walker.analysis import AnalysisError


def width(gap_below, gap_above):
    gaps = [g for g in (gap_below, gap_above) if g is not None and g > 0]
    return min(gaps) / 3.0 if gaps else 1.0


MIN_TERM_WIDTH = 0.01  # the smallest term width the FuzzyController's cfg accepts (deg or N m)
WIDTH_RULES = ("paper", "spread")
TORQUE_SOURCES = ("sensor", "grip")
HALF = math.sqrt(2.0 * math.log(2.0))  # a Gaussian term is 0.5 this many widths from its centre


def crossover(m1, s1, m2, s2):
    """Where N(m1, s1) and N(m2, s2) are equally likely, between m1 < m2; when the wider one dominates the whole
    interval (no such point between them), where the two are equally many sds away."""
    equal_z = (m1 * s2 + m2 * s1) / (s1 + s2)
    if not (s1 > 0 and s2 > 0) or abs(s1 - s2) < 1e-9 * (s1 + s2):
        return (m1 + m2) / 2.0 if not (s1 > 0 and s2 > 0) else equal_z
    # log N1 = log N2: a x^2 + b x + c = 0
    a = 1.0 / s2 ** 2 - 1.0 / s1 ** 2
    b = 2.0 * (m1 / s1 ** 2 - m2 / s2 ** 2)
    c = m2 ** 2 / s2 ** 2 - m1 ** 2 / s1 ** 2 + 2.0 * math.log(s2 / s1)
    disc = b * b - 4 * a * c
    if disc >= 0:
        for x in ((-b - math.sqrt(disc)) / (2 * a), (-b + math.sqrt(disc)) / (2 * a)):
            if m1 < x < m2:
                return x
    return equal_z


def _check_order(centres, names, what, unit):
    """centres ascending by the term order; names: the directions (L/S/R) they come from. Returns, per outer
    term (Low, High), None when it separates from Middle, else why not."""
    if not all(np.isfinite(centres)):
        raise AnalysisError("%s: a direction has no samples (means %s); record left turns, straight walking "
                            "and right turns" % (what, [round(float(c), 3) for c in centres]))
    return ["%s %.2f is not above %s %.2f %s (short by %.2f %s)"
            % (names[i + 1], centres[i + 1], names[i], centres[i], unit, centres[i] - centres[i + 1], unit)
            if not centres[i + 1] > centres[i] else None for i in range(2)]


# The paper's table reads a Positive sensor torque at Middle abduction as Straight: with one hand, Positive there
# is the push's own lever arm. On the grip torque Positive is a deliberate left twist, so Middle x Positive is
# Gentle Left, the mirror of Middle x Negative (Gentle Right); the rest of the table stays the paper's.
GRIP_RULES = {"rule_middle_positive": 3}  # FuzzyController.cfg: 3 = GentleLeft

MIN_SEPARATION = 1.64  # [sd of the middle direction] no crossover nearer Middle: <= 5 % of it on either side
# An outer centre lies at least this many times the crossover's distance from Middle beyond the crossover: then
# the outer term is at least as wide as Middle and has the larger membership at every posture beyond it (a
# narrower Gaussian would hand extreme postures back to Middle).
OUTER_BEYOND = 1.0


UNUSED_Z = 4.0  # [sd of the middle direction] where an unused outer term starts to beat Middle (6e-5 beyond)
BOUNDS = {"deg": (0.0, 180.0), "N m": (-50.0, 50.0)}  # FuzzyController.cfg's centre ranges


def _unused(side, mid, w_mid, sd_mid, bound):
    """An outer term (side -1: Low, +1: High) that beats Middle only beyond UNUSED_Z sds of Middle: centred as far
    again beyond that point, as wide as that makes it meet Middle there (Gaussian memberships are equal where
    the two are equally many widths away), inside the cfg's range."""
    x = mid + side * UNUSED_Z * max(sd_mid, w_mid)
    c = mid + 2.0 * side * UNUSED_Z * max(sd_mid, w_mid)
    c = max(c, bound[0] + MIN_TERM_WIDTH) if side < 0 else min(c, bound[1] - MIN_TERM_WIDTH)
    return c, max(MIN_TERM_WIDTH, w_mid * abs(c - x) / abs(x - mid)) if side * (c - x) > 0 else MIN_TERM_WIDTH


def _terms(centres, sds, rule):
    """[(centre, width)] * 3 for the terms Low / Middle / High (or Negative / Neutral / Positive)."""
    lo, mid, hi = centres
    if rule == "paper":
        return [(lo, width(None, mid - lo)), (mid, width(mid - lo, hi - mid)), (hi, width(hi - mid, None))]
    # spread: each crossover where the two labelled distributions are equally likely, but never nearer the
    # middle term's centre than MIN_SEPARATION of its sd (so its own direction stays its own); an outer mean
    # nearer than OUTER_BEYOND beyond its crossover (a posture that barely separates) moves out to there.
    # Middle is 0.5 at the nearer crossover; each outer term is as wide as it takes to meet Middle exactly at its.
    sd_mid = sds[1] if np.isfinite(sds[1]) and sds[1] > 0 else 0.0
    x_lo = min(crossover(lo, sds[0], mid, sds[1]), mid - MIN_SEPARATION * sd_mid)
    x_hi = max(crossover(mid, sds[1], hi, sds[2]), mid + MIN_SEPARATION * sd_mid)
    c_lo = min(lo, x_lo - OUTER_BEYOND * (mid - x_lo))
    c_hi = max(hi, x_hi + OUTER_BEYOND * (x_hi - mid))
    w_mid = min(mid - x_lo, x_hi - mid) / HALF
    return [(c_lo, (x_lo - c_lo) * w_mid / (mid - x_lo)), (mid, w_mid), (c_hi, (c_hi - x_hi) * w_mid / (x_hi - mid))]


def _three(centres, sds, names, what, unit, rule):
    """(terms, unused): the three terms, and per outer term (Low, High) None or why it is unused."""
    why = _check_order(centres, names, what, unit)
    for k in (0, 1):  # a separating side whose terms would still be narrower than the controller accepts
        t = _terms(*_mirrored(centres, sds, k), rule) if why[k] is None else None
        if t is not None and min(t[2 * k][1], t[1][1]) < MIN_TERM_WIDTH:
            why[k] = "%s and %s %s means %.3f %s apart, closer than the controller's smallest width (%.2f)" % (
                names[2 * k], names[1], what, abs(centres[2 * k] - centres[1]), unit, MIN_TERM_WIDTH)
    if why[0] and why[1]:
        raise AnalysisError("%s means do not separate either turn from straight walking: %s; this recording "
                            "cannot calibrate the fuzzy terms" % (what, "; ".join(why)))
    if not (why[0] or why[1]):
        return _terms(centres, sds, rule), why
    # Middle's width from the separating side alone; the other side's term unused
    keep = 0 if why[1] else 1
    terms = _terms(*_mirrored(centres, sds, keep), rule)
    sd_mid = sds[1] if np.isfinite(sds[1]) and sds[1] > 0 else 0.0
    k = 1 - keep
    terms[2 * k] = _unused(2 * k - 1, centres[1], terms[1][1], sd_mid, BOUNDS[unit])
    return terms, why


def _mirrored(centres, sds, keep):
    """centres and sds with the other outer direction replaced by the mirror image, about Middle, of the one
    kept (0: Low, 1: High): terms from them take Middle's width from the kept side alone."""
    c, s = list(centres), list(sds)
    if keep == 0:
        c[2], s[2] = 2 * c[1] - c[0], s[0]
    else:
        c[0], s[0] = 2 * c[1] - c[2], s[2]
    return c, s


def profile_from(result, width_rule="paper", torque_source="sensor"):
    """Fuzzy-controller parameters (config/users/*.yaml keys, all of them cfg keys but `notes`) from an analysis
    result, by the width rule (paper | spread, for the angle and the torque terms) and with the torque_source's
    terms (sensor | grip; the module docstring says how each is placed). `notes`, present only when a term is
    unused, says which direction lost which input and why."""
    if width_rule not in WIDTH_RULES or torque_source not in TORQUE_SOURCES:
        raise AnalysisError("width_rule must be one of %s and torque_source one of %s (got %r, %r)"
                            % (WIDTH_RULES, TORQUE_SOURCES, width_rule, torque_source))
    t1 = result["table1"]
    # term order Low, Middle, High: a right arm's Low is its right-turn posture
    order = "RSL" if result["side"] == "right" else "LSR"
    # centres from the smoothed means (Table I); spreads from the unsmoothed inputs the controller reads
    ang, ang_why = _three([t1[k]["angle"][0] for k in order], [t1[k]["angle_raw"][1] for k in order], order,
                          "angle", "deg", width_rule)
    if torque_source == "sensor":
        tc = [t1[k]["torque"][0] for k in "RSL"]
        tsd = [t1[k]["torque_raw"][1] for k in "RSL"]
    else:
        if "grip" not in t1["S"]:
            raise AnalysisError("the recording has no grip torque (ft/handle grip_torque); calibrate the "
                                "sensor-torque terms or record with this version's HandleStage")
        straight = t1["S"]["grip"][0]
        tc = [t1["R"]["grip"][0] - straight, 0.0, t1["L"]["grip"][0] - straight]
        tsd = [t1[k]["grip_raw"][1] for k in "RSL"]
    tq, tq_why = _three(tc, tsd, "RSL", "%s torque" % torque_source, "N m", width_rule)
    # which direction each unused term belongs to: the angle's Low / High by the arm, the torque's R / L
    unused_angle = {order[2 * k]: w for k, w in enumerate(ang_why) if w}
    unused_torque = {"RL"[k]: w for k, w in enumerate(tq_why) if w}
    both = sorted(set(unused_angle) & set(unused_torque))
    if both:
        raise AnalysisError("%s separates neither by posture (%s) nor by torque (%s); this recording cannot "
                            "calibrate the fuzzy terms" % (both[0], unused_angle[both[0]], unused_torque[both[0]]))
    notes = ["posture not used for %s: %s; %s steers by the %s torque alone" % (d, w, d, torque_source)
             for d, w in sorted(unused_angle.items())]
    notes += ["%s torque not used for %s: %s; %s steers by the posture alone" % (torque_source, d, w, d)
              for d, w in sorted(unused_torque.items())]
    prof = {"side": result["side"], "torque_source": torque_source}
    if notes:
        prof["notes"] = notes  # not a cfg key: controllers.fuzzy_params leaves it out
    if torque_source == "grip":
        prof.update(GRIP_RULES)
    for (c, w), name in zip(ang, ("low", "middle", "high")):
        prof["angle_%s_center" % name] = round(float(c), 4)
        prof["angle_%s_width" % name] = round(float(w), 4)
    for (c, w), name in zip(tq, ("negative", "neutral", "positive")):
        prof["torque_%s_center" % name] = round(float(c), 4)
        prof["torque_%s_width" % name] = round(float(w), 4)
    return prof


def straight_misfires(result, prof):
    """How often Experiment-1 straight walking (label S, its unsmoothed abduction, as the controller reads it)
    would have had Low or High stronger than Middle under the profile's angle terms: (share Low, share High),
    each in [0, 1]."""
    a = result["samples_raw"]["S"][:, 0]
    if len(a) == 0:
        return float("nan"), float("nan")

    def mu(name):
        c, w = prof["angle_%s_center" % name], prof["angle_%s_width" % name]
        return np.exp(-0.5 * ((a - c) / w) ** 2)
    mid = mu("middle")
    return float(np.mean(mu("low") > mid)), float(np.mean(mu("high") > mid))


RULE_TEXT = {
    "paper": "# Centres are the Experiment-1 means per direction of movement; widths a third of the gap to the\n"
             "# nearest neighbouring centre (the paper's rule).",
    "spread": "# Centres are the Experiment-1 means per direction of movement (an outer one moved out where it lies\n"
              "# too near straight walking); neighbouring terms cross where the two directions' Experiment-1\n"
              "# distributions are equally likely, at least 1.64 sd of the middle one from its centre (the spread rule).",
}
SOURCE_TEXT = {
    "sensor": "# Torque terms on the sensor's yaw torque (the paper's input).",
    "grip": "# Torque terms on the working hand's grip torque: Neutral is the relaxed hand (0), Negative and\n"
            "# Positive the deliberate twist (turning minus straight walking in Experiment 1).",
}


def profile_yaml(prof, source, width_rule="paper"):
    rule = width_rule
    lines = ["# fuzzy_walker user profile written by `calibrate` from %s." % source,
             RULE_TEXT[rule], SOURCE_TEXT[prof.get("torque_source", "sensor")],
             "# Angles in deg, torques in N m. Load with walker.launch profile:=THIS.",
             "side: %s" % prof["side"], "torque_source: %s" % prof.get("torque_source", "sensor")]
    for k in ("angle_low", "angle_middle", "angle_high", "torque_negative", "torque_neutral", "torque_positive"):
        lines.append("%s_center: %.4f" % (k, prof[k + "_center"]))
        lines.append("%s_width: %.4f" % (k, prof[k + "_width"]))
    for k in sorted(x for x in prof if x.startswith("rule_")):
        lines.append("%s: %d  # differs from the paper's table (see calibration.GRIP_RULES)" % (k, prof[k]))
    lines += ["# Note: %s." % n for n in prof.get("notes", [])]
    return "\n".join(lines) + "\n"
