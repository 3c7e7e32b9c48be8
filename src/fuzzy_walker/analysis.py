"""The paper's Experiment-1 analysis, for simulated and real recordings alike.

Input: time series of the shoulder abduction (intent/abduction, raw per-skeleton angle of valid skeletons),
the handle yaw torque (ft/handle) and the base's odometry (base/odom). Steps, as in the paper's Section IV:
1. resample onto a 50 Hz grid (the paper's recording rate) holding the newest sample; a grid point whose
   newest sample of any input is older than `max_gap` is a gap, and nothing is smoothed or paired across it;
2. split into trials: stretches where the walker moves (|v| > `moving_speed`) for at least `min_trial`, with
   `trim` seconds cut at both ends (the paper excludes the acceleration and deceleration phases); a gap
   inside a trial stays a gap, it does not split the trial;
3. smooth angle and torque with a centred moving average of window 60 samples, over the valid samples of
   each window (a window less than half valid gives no value);
4. label each sample by the base's yaw rate: L (> `turn_rate`), R (< -`turn_rate`), S otherwise; a turn
   shorter than `min_turn` is left unlabelled;
5. Table I: mean and sd of the angle per label, and paired t-tests L vs S and S vs R, pairing each turn's
   samples with as many samples of the straight walking just before it in the same trial;
6. Table II: the Pearson correlation of angle and torque per trial, averaged per trial type (SL: the trial
   turned left by more than 45 deg, SR: right, S: neither);
7. thresholds (profile_from), by one of two rules:
   - "paper": the angle and sensor-torque means per label become the fuzzy terms' centres, widths a third of
     the gap to the nearest neighbouring centre (the rule config/users/*.yaml follow);
   - "spread": the same centres, but each pair of neighbouring terms crosses where the two labelled
     Experiment-1 distributions (Gaussian fits of the unsmoothed inputs, as the controller reads them) are
     equally likely, and never nearer the middle term than MIN_SEPARATION of its sd; a turn mean too near
     that crossover moves out, so the outer term is at least as wide as Middle. So a user whose straight-walking abduction spreads widely gets a wide
     Middle term, not one that hands the straight walking to High;
   and with one of two torque inputs:
   - "sensor": the sensor's yaw torque, centred on the Experiment-1 means (the paper);
   - "grip": the working hand's own torque about its grip. Under the conventional controller the wrist
     counters the push all the time, so the straight-walking grip torque is about -(r x F), not zero; a
     relaxed hand under the fuzzy controller gives zero. So Neutral is centred on 0 and Negative / Positive on
     the deliberate twist: the turn segments' mean minus the straight segments' mean.

Units: s, deg, N m, rad/s, m/s.
"""
import math

import numpy as np
from scipy import stats

from fuzzy_walker import topics

GRID_RATE = 50.0  # [Hz]
WINDOW = 60  # samples, the paper's moving-average window

DEFAULTS = {
    "max_gap": 0.25,  # [s]
    "moving_speed": 0.05,  # [m/s]
    "min_trial": 3.0,  # [s]
    "trim": 1.5,  # [s]
    "turn_rate": 0.12,  # [rad/s]
    "min_turn": 1.0,  # [s]
    "rate_window": 25,  # samples of the yaw-rate and speed smoothing (0.5 s)
}


class AnalysisError(Exception):
    """The recording cannot give what was asked; the message says why."""


# ------------------------------------------------------------------ statistics

def moving_average(x, window=WINDOW):
    """Centred moving average; returns the len(x) - window + 1 full-window values (no edge padding)."""
    x = np.asarray(x, dtype=float)
    if window < 1 or len(x) < window:
        return np.empty(0)
    c = np.cumsum(np.concatenate([[0.0], x]))
    return (c[window:] - c[:-window]) / window


def pearson(x, y):
    """Pearson's r of two equal series of at least 3 samples (scipy.stats.pearsonr); NaN when either series is
    constant, where r is not defined."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if len(x) != len(y) or len(x) < 3:
        raise ValueError("pearson: need two equal series of at least 3 samples")
    if np.ptp(x) == 0.0 or np.ptp(y) == 0.0:
        return float("nan")
    return float(stats.pearsonr(x, y)[0])


def paired_t(a, b):
    """Paired t-test of a - b (scipy.stats.ttest_rel): (t statistic, two-sided p, degrees of freedom). Differences
    that are all the same have no spread: t is infinite with p 0 when they are not zero, both NaN when they are."""
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    n = len(d)
    if n < 2:
        raise ValueError("paired t-test: need at least 2 pairs")
    if np.ptp(d) == 0.0:
        return (float("inf") if d[0] != 0 else float("nan")), (0.0 if d[0] != 0 else float("nan")), n - 1
    t, p = stats.ttest_rel(a, b)[:2]
    return float(t), float(p), n - 1


def mean_sd(x):
    x = np.asarray(x, dtype=float)
    return (float(x.mean()), float(x.std(ddof=1))) if len(x) > 1 else (float("nan"), float("nan"))


# ------------------------------------------------------------------ series

def hold_resample(t_src, v_src, grid, max_gap):
    """Newest sample at or before each grid time; NaN where there is none newer than max_gap."""
    t_src = np.asarray(t_src, dtype=float)
    v_src = np.asarray(v_src, dtype=float)
    out = np.full(len(grid), np.nan)
    if len(t_src) == 0:
        return out
    order = np.argsort(t_src, kind="stable")
    t_src, v_src = t_src[order], v_src[order]
    idx = np.searchsorted(t_src, grid, side="right") - 1
    ok = idx >= 0
    age = np.full(len(grid), np.inf)
    age[ok] = grid[ok] - t_src[idx[ok]]
    good = ok & (age <= max_gap)
    out[good] = v_src[idx[good]]
    return out


def runs(mask):
    """(start, stop) index pairs of the True runs of a boolean array."""
    m = np.concatenate([[False], np.asarray(mask, dtype=bool), [False]])
    d = np.diff(m.astype(int))
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1)))


def centred(x, window, min_valid=None):
    """Centred moving average aligned with x, over the valid (finite) samples of each window.

    A window with fewer than min_valid (default: half the window) valid samples gives NaN, so a gap in the
    recording never gets filled in by smoothing across it."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    out = np.full(n, np.nan)
    if n < window:
        return out
    min_valid = (window + 1) // 2 if min_valid is None else min_valid
    good = np.isfinite(x)
    s = moving_average(np.where(good, x, 0.0), window) * window
    c = moving_average(good.astype(float), window) * window
    lo = (window - 1) // 2
    with np.errstate(invalid="ignore", divide="ignore"):
        out[lo:lo + len(s)] = np.where(c >= min_valid - 1e-9, s / np.maximum(c, 1.0), np.nan)
    return out


def check_params(params):
    """DEFAULTS updated with params; raises AnalysisError for an unknown, non-finite or absurd one."""
    p = dict(DEFAULTS)
    p.update(params or {})
    unknown = set(p) - set(DEFAULTS)
    if unknown:
        raise AnalysisError("unknown analysis parameter(s) %s" % ", ".join(sorted(unknown)))
    for k, v in p.items():  # each a finite number > 0 (trim may be 0)
        if not (isinstance(v, (int, float)) and math.isfinite(v) and (v > 0 or (k == "trim" and v == 0))):
            raise AnalysisError("analysis parameter %s must be a finite number > 0 (got %r)" % (k, v))
    if int(p["rate_window"]) != p["rate_window"]:
        raise AnalysisError("analysis parameter rate_window must be a whole number of samples")
    return p


def analyse(series, side="right", params=None):
    """series: dict with 'angle', 'torque', 'speed', 'yaw_rate', each a (times, values) pair.

    Returns a dict with 'trials', 'table1', 'table2', 'profile' and the smoothed samples per label."""
    p = check_params(params)
    if side not in ("right", "left"):
        raise AnalysisError("side must be right or left (got %r)" % (side,))
    for k in ("angle", "torque", "speed", "yaw_rate"):
        if k not in series or len(series[k][0]) == 0:
            raise AnalysisError("no %s samples in the recording" % k)
    # the grip torque is optional (a recording without it calibrates the sensor-torque terms only)
    series = {k: v for k, v in series.items() if k != "grip" or len(v[0]) > 0}
    has_grip = "grip" in series
    t_lo = max(float(np.min(series[k][0])) for k in series)
    t_hi = min(float(np.max(series[k][0])) for k in series)
    if not t_hi - t_lo > p["min_trial"]:
        raise AnalysisError("the inputs overlap for %.1f s only; nothing to analyse" % max(0.0, t_hi - t_lo))
    grid = np.arange(t_lo, t_hi, 1.0 / GRID_RATE)
    v = {k: hold_resample(series[k][0], series[k][1], grid, p["max_gap"]) for k in series}
    valid = np.all([np.isfinite(v[k]) for k in v], axis=0)

    trim = int(round(p["trim"] * GRID_RATE))
    min_trial = int(round(p["min_trial"] * GRID_RATE))
    min_turn = int(round(p["min_turn"] * GRID_RATE))
    rw = int(p["rate_window"])
    trials, pooled, pooled_raw = [], {"L": [], "S": [], "R": []}, {"L": [], "S": [], "R": []}
    pairs = {"LS": ([], []), "SR": ([], [])}
    speed = centred(v["speed"], rw)
    moving = np.abs(np.nan_to_num(speed)) > p["moving_speed"]
    for ma, mb in runs(moving):  # a gap inside a trial stays a gap; it does not split the trial
        if mb - ma < min_trial:
            continue
        s0, s1 = ma + trim, mb - trim
        if s1 - s0 < WINDOW + rw:
            continue
        ang = centred(v["angle"][s0:s1], WINDOW)
        tq = centred(v["torque"][s0:s1], WINDOW)
        gr = centred(v["grip"][s0:s1], WINDOW) if has_grip else None
        w = centred(v["yaw_rate"][s0:s1], rw)
        ok = np.isfinite(ang) & np.isfinite(tq) & np.isfinite(w)
        if has_grip:
            ok &= np.isfinite(gr)
        if ok.sum() < 3:
            continue
        label = np.full(s1 - s0, "U")
        label[ok] = "S"
        label[ok & (w > p["turn_rate"])] = "L"
        label[ok & (w < -p["turn_rate"])] = "R"
        for turn in ("L", "R"):
            for ra, rb in runs(label == turn):
                if rb - ra < min_turn:
                    label[ra:rb] = "U"
        heading = float(np.nansum(v["yaw_rate"][s0:s1]) / GRID_RATE)
        kind = "SL" if heading > math.pi / 4 else "SR" if heading < -math.pi / 4 else "S"
        r = pearson(ang[ok], tq[ok])
        trials.append({"type": kind, "start": float(grid[s0]), "end": float(grid[s1 - 1]), "pearson": r,
                       "turned_deg": math.degrees(heading), "samples": int(ok.sum()),
                       "gap_fraction": float(1.0 - valid[s0:s1].mean())})
        cols = (ang, tq, gr) if has_grip else (ang, tq)
        # the unsmoothed inputs as the controllers see them (their own filters are a few samples long)
        raw = [v[k][s0:s1] for k in (("angle", "torque", "grip") if has_grip else ("angle", "torque"))]
        raw_ok = np.all([np.isfinite(c) for c in raw], axis=0)
        for k in pooled:
            pooled[k].append(np.stack([c[label == k] for c in cols], axis=1))
            pooled_raw[k].append(np.stack([c[(label == k) & raw_ok] for c in raw], axis=1))
        # pairs: each turn against the straight walking just before it
        for turn, key in (("L", "LS"), ("R", "SR")):
            for ra, rb in runs(label == turn):
                before = np.flatnonzero(label[:ra] == "S")
                n = min(rb - ra, len(before))
                if n < 2:
                    continue
                straight = ang[before[-n:]]
                turning = ang[ra:ra + n]
                if key == "LS":
                    pairs[key][0].append(turning)
                    pairs[key][1].append(straight)
                else:
                    pairs[key][0].append(straight)
                    pairs[key][1].append(turning)
    if not trials:
        raise AnalysisError("no trial found: the walker never moved faster than %.2f m/s for %.1f s without a "
                            "gap in the inputs" % (p["moving_speed"], p["min_trial"]))
    width = 3 if has_grip else 2
    samples = {k: (np.concatenate(vv) if vv else np.empty((0, width))) for k, vv in pooled.items()}
    samples_raw = {k: (np.concatenate(vv) if vv else np.empty((0, width))) for k, vv in pooled_raw.items()}
    table1 = {}
    for k in ("L", "S", "R"):
        table1[k] = {"angle": mean_sd(samples[k][:, 0]), "torque": mean_sd(samples[k][:, 1]),
                     "n": int(len(samples[k])),
                     # spreads of the unsmoothed inputs: what the spread rule sizes the terms by
                     "angle_raw": mean_sd(samples_raw[k][:, 0]), "torque_raw": mean_sd(samples_raw[k][:, 1])}
        if has_grip:
            table1[k]["grip"] = mean_sd(samples[k][:, 2])
            table1[k]["grip_raw"] = mean_sd(samples_raw[k][:, 2])
    for key in ("LS", "SR"):
        a_, b_ = pairs[key]
        if a_ and sum(len(x) for x in a_) >= 2:
            t, pv, df = paired_t(np.concatenate(a_), np.concatenate(b_))
            table1["t_" + key] = {"t": t, "p": pv, "df": df}
        else:
            table1["t_" + key] = None
    table2 = {}
    for kind in ("SL", "SR", "S"):
        rs = [tr["pearson"] for tr in trials if tr["type"] == kind and np.isfinite(tr["pearson"])]
        table2[kind] = {"mean": float(np.mean(rs)) if rs else float("nan"), "trials": len(rs)}
    return {"trials": trials, "table1": table1, "table2": table2, "samples": samples, "samples_raw": samples_raw,
            "side": side, "params": p}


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
    """centres ascending by the term order; names: the directions (L/S/R) they come from."""
    if not all(np.isfinite(centres)):
        raise AnalysisError("%s: a direction has no samples (means %s); record left turns, straight walking "
                            "and right turns" % (what, [round(float(c), 3) for c in centres]))
    bad = ["%s %.2f is not above %s %.2f %s (short by %.2f %s)"
           % (names[i + 1], centres[i + 1], names[i], centres[i], unit, centres[i] - centres[i + 1], unit)
           for i in range(2) if not centres[i + 1] > centres[i]]
    if bad:
        raise AnalysisError("%s means do not separate the directions: %s; this recording cannot calibrate the "
                            "fuzzy terms" % (what, "; ".join(bad)))


# The paper's table reads a Positive sensor torque at Middle abduction as Straight: with one hand, Positive there
# is the push's own lever arm. On the grip torque Positive is a deliberate left twist, so Middle x Positive is
# Gentle Left, the mirror of Middle x Negative (Gentle Right); the rest of the table stays the paper's.
GRIP_RULES = {"rule_middle_positive": 3}  # FuzzyController.cfg: 3 = GentleLeft

MIN_SEPARATION = 1.64  # [sd of the middle direction] no crossover nearer Middle: <= 5 % of it on either side
# An outer centre lies at least this many times the crossover's distance from Middle beyond the crossover: then
# the outer term is at least as wide as Middle and has the larger membership at every posture beyond it (a
# narrower Gaussian would hand extreme postures back to Middle).
OUTER_BEYOND = 1.0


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
    _check_order(centres, names, what, unit)
    terms = _terms(centres, sds, rule)
    if min(w for _, w in terms) < MIN_TERM_WIDTH:
        raise AnalysisError("%s means %.3f, %.3f, %.3f %s lie too close together to separate the directions (a "
                            "term would be narrower than the controller's smallest width, %.2f)"
                            % ((what,) + tuple(centres) + (unit, MIN_TERM_WIDTH)))
    return terms


def profile_from(result, width_rule="paper", torque_source="sensor"):
    """Fuzzy-controller parameters (config/users/*.yaml keys, all of them cfg keys) from an analysis result, by
    the width rule (paper | spread, for the angle and the torque terms) and with the torque_source's terms
    (sensor | grip; the module docstring says how each is placed)."""
    if width_rule not in WIDTH_RULES or torque_source not in TORQUE_SOURCES:
        raise AnalysisError("width_rule must be one of %s and torque_source one of %s (got %r, %r)"
                            % (WIDTH_RULES, TORQUE_SOURCES, width_rule, torque_source))
    t1 = result["table1"]
    # term order Low, Middle, High: a right arm's Low is its right-turn posture
    order = "RSL" if result["side"] == "right" else "LSR"
    # centres from the smoothed means (Table I); spreads from the unsmoothed inputs the controller reads
    ang = _three([t1[k]["angle"][0] for k in order], [t1[k]["angle_raw"][1] for k in order], order,
                 "angle", "deg", width_rule)
    if torque_source == "sensor":
        tc = [t1[k]["torque"][0] for k in "RSL"]
        tsd = [t1[k]["torque_raw"][1] for k in "RSL"]
    else:
        if "grip" not in t1["S"]:
            raise AnalysisError("the recording has no grip torque (ft/handle grip_torque); calibrate the "
                                "sensor-torque terms or record with this version's FtInput")
        straight = t1["S"]["grip"][0]
        tc = [t1["R"]["grip"][0] - straight, 0.0, t1["L"]["grip"][0] - straight]
        tsd = [t1[k]["grip_raw"][1] for k in "RSL"]
    tq = _three(tc, tsd, "RSL", "%s torque" % torque_source, "N m", width_rule)
    prof = {"side": result["side"], "torque_source": torque_source}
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
        lines.append("%s: %d  # differs from the paper's table (see analysis.GRIP_RULES)" % (k, prof[k]))
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ bags

def read_bag(path, extra=()):
    """The analysis inputs from a bag (read-only), keyed as analyse() wants, plus raw messages of `extra`
    topics as (bag time, message) lists. Raises AnalysisError naming any missing topic."""
    import rosbag  # only here, so the statistics import without ROS

    with rosbag.Bag(path, "r") as bag:
        info = bag.get_type_and_topic_info().topics
        missing = [t for t in topics.ANALYSIS.values() if t not in info or info[t].message_count == 0]
        if missing:
            raise AnalysisError("%s lacks the topic(s) %s (needs %s); was it recorded from the walker graph?"
                                % (path, ", ".join(missing), ", ".join(topics.ANALYSIS.values())))
        s = {k: ([], []) for k in ("angle", "torque", "grip", "speed", "yaw_rate")}
        raw = {t: [] for t in extra}
        for topic, msg, t in bag.read_messages(topics=list(topics.ANALYSIS.values()) + list(extra)):
            if topic == topics.ANALYSIS["abduction"]:
                if msg.valid and math.isfinite(msg.angle_raw_deg):
                    s["angle"][0].append(msg.header.stamp.to_sec())
                    s["angle"][1].append(msg.angle_raw_deg)
            elif topic == topics.HANDLE:
                if math.isfinite(msg.yaw_torque):
                    s["torque"][0].append(msg.header.stamp.to_sec())
                    s["torque"][1].append(msg.yaw_torque)
                if math.isfinite(msg.grip_torque):
                    s["grip"][0].append(msg.header.stamp.to_sec())
                    s["grip"][1].append(msg.grip_torque)
            elif topic == topics.ODOM:
                if not (math.isfinite(msg.twist.twist.linear.x) and math.isfinite(msg.twist.twist.angular.z)):
                    continue
                st = msg.header.stamp.to_sec()
                s["speed"][0].append(st)
                s["speed"][1].append(msg.twist.twist.linear.x)
                s["yaw_rate"][0].append(st)
                s["yaw_rate"][1].append(msg.twist.twist.angular.z)
            if topic in raw:
                raw[topic].append((t.to_sec(), msg))
    return {k: (np.array(a), np.array(b)) for k, (a, b) in s.items()}, raw


def read_sessions(paths):
    """The analysis inputs of one participant's session recorded in several bags (one per trial, or a few
    sessions): their times do not overlap, so the series concatenate, in time order."""
    merged = None
    for path in paths:
        series, _ = read_bag(path)
        if merged is None:
            merged = series
        else:
            merged = {k: tuple(np.concatenate([merged[k][i], series[k][i]]) for i in (0, 1)) for k in merged}
    if merged is None:
        raise AnalysisError("no recording given")
    for k, (t, v) in merged.items():
        order = np.argsort(t, kind="stable")
        merged[k] = (t[order], v[order])
    return merged
