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
7. thresholds: the angle and torque means per label become the fuzzy terms' centres, widths a third of the gap
   to the nearest neighbouring centre (the rule config/users/*.yaml follow).

Units: s, deg, N m, rad/s, m/s.
"""
import math

import numpy as np
from scipy import stats as _scipy_stats  # p-values only; the statistics themselves are computed here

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


# ------------------------------------------------------------------ statistics (checked against scipy in tests)

def moving_average(x, window=WINDOW):
    """Centred moving average; returns the len(x) - window + 1 full-window values (no edge padding)."""
    x = np.asarray(x, dtype=float)
    if window < 1 or len(x) < window:
        return np.empty(0)
    c = np.cumsum(np.concatenate([[0.0], x]))
    return (c[window:] - c[:-window]) / window


def pearson(x, y):
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if len(x) != len(y) or len(x) < 3:
        raise ValueError("pearson: need two equal series of at least 3 samples")
    dx, dy = x - x.mean(), y - y.mean()
    den = math.sqrt(float(dx @ dx) * float(dy @ dy))
    if den == 0.0:
        return float("nan")
    return float(np.clip(dx @ dy / den, -1.0, 1.0))


def paired_t(a, b):
    """Paired t-test of a - b: (t statistic, two-sided p, degrees of freedom)."""
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    n = len(d)
    if n < 2:
        raise ValueError("paired t-test: need at least 2 pairs")
    sd = float(np.std(d, ddof=1))
    if sd == 0.0:
        return (float("inf") if d.mean() != 0 else float("nan")), (0.0 if d.mean() != 0 else float("nan")), n - 1
    t = float(d.mean() / (sd / math.sqrt(n)))
    p = float(2.0 * _scipy_stats.t.sf(abs(t), n - 1))
    return t, p, n - 1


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
    trials, pooled = [], {"L": [], "S": [], "R": []}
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
        w = centred(v["yaw_rate"][s0:s1], rw)
        ok = np.isfinite(ang) & np.isfinite(tq) & np.isfinite(w)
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
        for k in pooled:
            pooled[k].append(np.stack([ang[label == k], tq[label == k]], axis=1))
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
    samples = {k: (np.concatenate(vv) if vv else np.empty((0, 2))) for k, vv in pooled.items()}
    table1 = {}
    for k in ("L", "S", "R"):
        table1[k] = {"angle": mean_sd(samples[k][:, 0]), "torque": mean_sd(samples[k][:, 1]),
                     "n": int(len(samples[k]))}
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
    return {"trials": trials, "table1": table1, "table2": table2, "samples": samples, "side": side,
            "params": p}


def width(gap_below, gap_above):
    gaps = [g for g in (gap_below, gap_above) if g is not None and g > 0]
    return min(gaps) / 3.0 if gaps else 1.0


MIN_TERM_WIDTH = 0.01  # the smallest term width the FuzzyController's cfg accepts (deg or N m)


def _three(lo, mid, hi, what, unit):
    if not all(np.isfinite([lo, mid, hi])):
        raise AnalysisError("%s: a direction has no samples (means %s); record left turns, straight walking "
                            "and right turns" % (what, [lo, mid, hi]))
    if not (lo < mid < hi):
        raise AnalysisError("%s means do not separate the directions (%.2f, %.2f, %.2f %s must ascend); this "
                            "recording cannot calibrate the fuzzy terms" % (what, lo, mid, hi, unit))
    terms = [(lo, width(None, mid - lo)), (mid, width(mid - lo, hi - mid)), (hi, width(hi - mid, None))]
    if min(w for _, w in terms) < MIN_TERM_WIDTH:
        raise AnalysisError("%s means %.3f, %.3f, %.3f %s lie too close together to separate the directions (a "
                            "term would be narrower than the controller's smallest width, %.2f)"
                            % (what, lo, mid, hi, unit, MIN_TERM_WIDTH))
    return terms


def profile_from(result):
    """Fuzzy-controller parameters (config/users/*.yaml keys) from an analysis result."""
    t1 = result["table1"]
    a = {k: t1[k]["angle"][0] for k in "LSR"}
    q = {k: t1[k]["torque"][0] for k in "LSR"}
    if result["side"] == "right":  # abduction rises for a left turn with the right arm
        ang = _three(a["R"], a["S"], a["L"], "angle", "deg")
    else:
        ang = _three(a["L"], a["S"], a["R"], "angle", "deg")
    tq = _three(q["R"], q["S"], q["L"], "torque", "N m")
    prof = {"side": result["side"]}
    for (c, w), name in zip(ang, ("low", "middle", "high")):
        prof["angle_%s_center" % name] = round(float(c), 4)
        prof["angle_%s_width" % name] = round(float(w), 4)
    for (c, w), name in zip(tq, ("negative", "neutral", "positive")):
        prof["torque_%s_center" % name] = round(float(c), 4)
        prof["torque_%s_width" % name] = round(float(w), 4)
    return prof


def profile_yaml(prof, source):
    lines = ["# fuzzy_walker user profile written by `calibrate` from %s." % source,
             "# Centres are the Experiment-1 means per direction of movement; widths a third of the gap to the",
             "# nearest neighbouring centre. Angles in deg, torques in N m. Load with walker.launch profile:=THIS.",
             "side: %s" % prof["side"]]
    for k in ("angle_low", "angle_middle", "angle_high", "torque_negative", "torque_neutral", "torque_positive"):
        lines.append("%s_center: %.4f" % (k, prof[k + "_center"]))
        lines.append("%s_width: %.4f" % (k, prof[k + "_width"]))
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ bags

TOPICS = {"abduction": "/intent/abduction", "handle": "/ft/handle", "odom": "/base/odom"}


def read_bag(path, extra=()):
    """The analysis inputs from a bag (read-only), keyed as analyse() wants, plus raw messages of `extra`
    topics as (bag time, message) lists. Raises AnalysisError naming any missing topic."""
    import rosbag  # only here, so the statistics import without ROS

    with rosbag.Bag(path, "r") as bag:
        info = bag.get_type_and_topic_info().topics
        missing = [t for t in TOPICS.values() if t not in info or info[t].message_count == 0]
        if missing:
            raise AnalysisError("%s lacks the topic(s) %s (needs %s); was it recorded from the walker graph?"
                                % (path, ", ".join(missing), ", ".join(TOPICS.values())))
        s = {k: ([], []) for k in ("angle", "torque", "speed", "yaw_rate")}
        raw = {t: [] for t in extra}
        for topic, msg, t in bag.read_messages(topics=list(TOPICS.values()) + list(extra)):
            if topic == TOPICS["abduction"]:
                if msg.valid and math.isfinite(msg.angle_raw_deg):
                    s["angle"][0].append(msg.header.stamp.to_sec())
                    s["angle"][1].append(msg.angle_raw_deg)
            elif topic == TOPICS["handle"]:
                if math.isfinite(msg.yaw_torque):
                    s["torque"][0].append(msg.header.stamp.to_sec())
                    s["torque"][1].append(msg.yaw_torque)
            elif topic == TOPICS["odom"]:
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
