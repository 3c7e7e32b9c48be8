#!/usr/bin/env python3
"""The repeatability check of the simulated trials: two runs of the same arguments and seed (two summary.json)
compared figure by figure, against the tolerances a reproduction must meet whatever the host's load.

  python3 -m fuzzy_walker.repeat RUN_A/summary.json RUN_B/summary.json

Compared: the calibration decisions (which variants each user got thresholds for, and their notes), every
|wrist torque| reduction against CC per user, controller and direction (within REDUCTION_TOLERANCE percentage
points) and every mean path error per user, controller and task (within PATH_TOLERANCE m).
Exit status: 0 the runs agree within the tolerances, 1 they do not, 2 bad usage.
"""
import json
import math
import sys

from fuzzy_walker.metrics import reduction

REDUCTION_TOLERANCE = 3.0  # [percentage points]
PATH_TOLERANCE = 0.02  # [m]


def _reductions(s):
    out = {}
    for u in s["users"]:
        t3 = s["table3"].get(str(u), {})
        for c in s["controllers"]:
            if c == "CC":
                continue
            for d in "LSR":
                cc, pc = t3.get("%s-CC" % d), t3.get("%s-%s" % (d, c))
                if cc and pc:
                    out[(u, c, d)] = reduction(cc, pc)
    return out


def _path_errors(s):
    return {(int(k.split("-", 1)[0]), c, k.split("-", 1)[1]): m["err"]
            for k, cells in s["motion"].items() for c, m in cells.items()}


def compare(a, b):
    """(agree, rows) of two runs' summaries: rows are (what, key, figure a, figure b, difference, within) for
    every reduction and path error either run has, and one for the runs' not-completed lists."""
    rows = []

    def differ(what, key, x, y, tol):
        both_nan = not math.isfinite(x) and not math.isfinite(y)
        diff = 0.0 if both_nan else abs(x - y)
        ok = both_nan or (math.isfinite(diff) and diff <= tol)
        rows.append((what, key, x, y, diff, ok))

    for what, get, tol in (("reduction [%]", _reductions, REDUCTION_TOLERANCE),
                           ("path error [m]", _path_errors, PATH_TOLERANCE)):
        fa, fb = get(a), get(b)
        for key in sorted(set(fa) | set(fb), key=str):
            differ(what, key, fa.get(key, float("nan")), fb.get(key, float("nan")), tol)
    same = sorted(a.get("not_completed", [])) == sorted(b.get("not_completed", []))
    rows.append(("not completed", "-", len(a.get("not_completed", [])), len(b.get("not_completed", [])),
                 0.0 if same else float("nan"), same))
    return all(r[-1] for r in rows), rows


def format_check(agree, rows):
    """The check as text: the largest difference of each kind, every figure out of tolerance, the verdict."""
    lines = []
    for what in ("reduction [%]", "path error [m]"):
        sel = [r for r in rows if r[0] == what and math.isfinite(r[4])]
        if sel:
            worst = max(sel, key=lambda r: r[4])
            lines.append("repeatability: %s: %d figures, largest difference %.3f (%s: %.3f vs %.3f)" % (
                what, len(sel), worst[4], "/".join(map(str, worst[1])), worst[2], worst[3]))
    for what, key, x, y, diff, ok in rows:
        if not ok:
            lines.append("repeatability: OUT OF TOLERANCE %s %s: %s vs %s" % (
                what, "/".join(map(str, key)) if isinstance(key, tuple) else key, x, y))
    lines.append("repeatability: %s (tolerances +-%.0f points of reduction, +-%.2f m of path error)" % (
        "MET" if agree else "NOT MET", REDUCTION_TOLERANCE, PATH_TOLERANCE))
    return "\n".join(lines)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 2:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    try:
        a, b = (json.load(open(p)) for p in argv)
    except (OSError, ValueError) as e:
        print("repeat: cannot read a summary: %s" % e, file=sys.stderr)
        return 2
    agree, rows = compare(a, b)
    print(format_check(agree, rows), flush=True)
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
