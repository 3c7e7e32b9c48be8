#!/usr/bin/env python3
"""Derive a user's fuzzy thresholds from a recorded Experiment-1 session (conventional controller).

  rosrun fuzzy_walker calibrate SESSION.bag [SESSION2.bag ...] --side right --out user6.yaml
  rosrun fuzzy_walker calibrate SESSION.bag --side right --out user6.yaml --width-rule spread --torque-source grip

The bag(s) need /intent/abduction, /ft/handle and /base/odom (record them with
`rosbag record /intent/abduction /ft/handle /base/odom` while the participant walks the courses). Any length,
any number of trials, gaps allowed. Prints the paper's Tables I and II for the session, the terms of both
calibrations (the paper's: sensor torque, widths a third of the gap; the improved: grip torque, widths from the
spread) with how often straight walking would have fired Low or High over Middle under each, and writes the
profile of the chosen rule and torque input (default the paper's).
The bags are only read. Exit status: 0 written, 2 bad usage, 3 the recording cannot calibrate (message says why).
"""
import argparse
import os
import sys

from fuzzy_walker import analysis, calibration
from fuzzy_walker.tables import format_table1, format_table2, format_terms


def main(argv=None):
    ap = argparse.ArgumentParser(prog="calibrate", description=__doc__.split("\n\n")[0])
    ap.add_argument("bags", nargs="+", help="rosbag(s) of one participant's Experiment-1 session")
    ap.add_argument("--side", choices=("right", "left"), required=True, help="the working arm")
    ap.add_argument("--out", required=True, help="profile YAML to write (config/users/ format)")
    ap.add_argument("--force", action="store_true", help="overwrite --out if it exists")
    ap.add_argument("--width-rule", choices=calibration.WIDTH_RULES, default="paper",
                    help="term widths: a third of the gap (paper) or from the directions' spread (spread)")
    ap.add_argument("--torque-source", choices=calibration.TORQUE_SOURCES, default="sensor",
                    help="the torque the terms are on: the sensor's (paper) or the hand's own at its grip")
    for k, v in analysis.DEFAULTS.items():
        ap.add_argument("--" + k.replace("_", "-"), type=type(v), default=v, help="analysis parameter (default %s)" % v)
    a = ap.parse_args(argv)
    out = os.path.abspath(a.out)
    if any(os.path.abspath(b) == out for b in a.bags):
        ap.error("--out must not be one of the input bags")
    if os.path.exists(out) and not a.force:
        ap.error("%s exists; pass --force to overwrite it" % a.out)
    for b in a.bags:
        if not os.path.isfile(b):
            ap.error("no such bag: %s" % b)
    params = {k: getattr(a, k) for k in analysis.DEFAULTS}
    try:
        analysis.check_params(params)
    except analysis.AnalysisError as e:
        ap.error(str(e))
    try:
        merged = analysis.read_sessions(a.bags)
        result = analysis.analyse(merged, side=a.side, params=params)
        prof = calibration.profile_from(result, a.width_rule, a.torque_source)
    except analysis.AnalysisError as e:
        print("calibrate: %s" % e, file=sys.stderr)
        return 3
    except Exception as e:  # a bag rosbag cannot read
        print("calibrate: cannot read the recording: %s" % e, file=sys.stderr)
        return 3
    print("Trials found: %d (%s)" % (len(result["trials"]), ", ".join(
        "%s %.0f deg" % (t["type"], t["turned_deg"]) for t in result["trials"])))
    print(format_table1({"session": result}))
    print(format_table2({"session": result}))
    print(format_terms({"session": result}))
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write(calibration.profile_yaml(prof, ", ".join(os.path.basename(b) for b in a.bags), a.width_rule))
    os.replace(tmp, out)
    for n in prof.get("notes", []):
        print("calibrate: %s" % n)
    print("calibrate: wrote %s (%s widths, %s torque%s)" % (a.out, a.width_rule, a.torque_source,
                                                           ", an unused term: see the notes above" if prof.get("notes") else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
