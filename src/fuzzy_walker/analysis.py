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
   turned left by more than 45 deg, SR: right, S: neither).
The fuzzy terms a participant's profile takes from such an analysis are fuzzy_walker.calibration's.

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


# ------------------------------------------------------------------ bags

def read_bag(path, extra=(), require=True):
    """The analysis inputs from a bag (read-only), keyed as analyse() wants, plus every message of the `extra`
    topics as (bag time, message) lists. Raises AnalysisError naming any missing input topic, unless require is
    False (then its series is empty)."""
    import rosbag  # only here, so the statistics import without ROS

    with rosbag.Bag(path, "r") as bag:
        info = bag.get_type_and_topic_info().topics
        missing = [t for t in topics.ANALYSIS.values() if t not in info or info[t].message_count == 0]
        if missing and require:
            raise AnalysisError("%s lacks the topic(s) %s (needs %s); was it recorded from the walker graph?"
                                % (path, ", ".join(missing), ", ".join(topics.ANALYSIS.values())))
        s = {k: ([], []) for k in ("angle", "torque", "grip", "speed", "yaw_rate")}
        raw = {t: [] for t in extra}
        for topic, msg, t in bag.read_messages(topics=list(topics.ANALYSIS.values()) + list(extra)):
            if topic in raw:
                raw[topic].append((t.to_sec(), msg))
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
                if math.isfinite(msg.twist.twist.linear.x) and math.isfinite(msg.twist.twist.angular.z):
                    st = msg.header.stamp.to_sec()
                    s["speed"][0].append(st)
                    s["speed"][1].append(msg.twist.twist.linear.x)
                    s["yaw_rate"][0].append(st)
                    s["yaw_rate"][1].append(msg.twist.twist.angular.z)
    return {k: (np.array(a), np.array(b)) for k, (a, b) in s.items()}, raw


def merge_series(series):
    """The analysis inputs of several recordings of one participant (read_bag's first part each: one per trial,
    or a few sessions), whose times do not overlap, as one recording in time order."""
    merged = None
    for one in series:
        if merged is None:
            merged = one
        else:
            merged = {k: tuple(np.concatenate([merged[k][i], one[k][i]]) for i in (0, 1)) for k in merged}
    if merged is None:
        raise AnalysisError("no recording given")
    for k, (t, v) in merged.items():
        order = np.argsort(t, kind="stable")
        merged[k] = (t[order], v[order])
    return merged


def read_sessions(paths):
    """The analysis inputs of one participant's session recorded in several bags (merge_series)."""
    return merge_series(read_bag(path)[0] for path in paths)
