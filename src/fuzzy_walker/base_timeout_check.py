"""Commissioning the real base: its own command timeout and time to stop, measured and written into the walker file.

  rosrun fuzzy_walker base_timeout_check --wheels-lifted --walker ~/walkers/ours.yaml [--device can0] [--speed 0.2]

If this computer crashes or freezes mid-walk, no program sends the base another frame, and what stops the wheels is
the Ranger's own command timeout, a firmware value AgileX does not document for the Mini V3 (other AgileX bases
state 500 ms). This tool measures it: with the walker's wheels off the ground, it drives the base at --speed through
the stack's own driver, stops sending, and reads the base's motion feedback (0x221) until it shows zero. It prints
the timeout and the time to stop, and writes both into the walker file (base: command_timeout, time_to_stop,
measured), where preflight shows them. It refuses to run unless told the wheels are lifted, and while a ranger_base
is on the ROS master (two programs on one base).
Exit status: 0 measured, 1 the measurement failed (the reason is printed), 2 refused or bad usage.
"""
import argparse
import datetime
import os
import re
import subprocess
import sys


def probe_path():
    """The built base_timeout_probe (beside the package's other programs)."""
    from catkin.find_in_workspaces import find_in_workspaces
    found = find_in_workspaces(["libexec"], project="fuzzy_walker", path="base_timeout_probe", first_match_only=True)
    return found[0] if found else None


def base_driver_running():
    """The node that publishes base/interface (a ranger_base) on a running master, or None; "unknown: <why>" when
    a master is up but will not say (refused then, like a driver: two programs must not command one base)."""
    import rosgraph
    if not rosgraph.is_master_online():
        return None
    try:
        for topic, nodes in rosgraph.Master("/base_timeout_check").getSystemState()[0]:
            if topic.endswith("/base/interface") and nodes:
                return nodes[0]
    except Exception as e:  # noqa: BLE001  (any failure of the query: not known to be free)
        return "unknown (the ROS master did not answer: %s)" % e
    return None


def parse(text):
    """{'command_timeout': s, 'time_to_stop': s, 'cruise': m/s} from the probe's output."""
    out = {}
    for line in text.splitlines():
        m = re.match(r"^(command_timeout|time_to_stop|cruise) ([-0-9.]+)$", line.strip())
        if m:
            out[m.group(1)] = float(m.group(2))
    return out


def write_walker_file(path, result, speed, when):
    """Replaces the top-level `base:` block of the walker file (or appends one), keeping everything else."""
    with open(path) as f:
        lines = f.read().splitlines()
    kept, skipping = [], False
    for line in lines:
        if re.match(r"^base:\s*(#.*)?$", line):
            skipping = True
            # and the comment lines right above it, written by this tool
            while kept and kept[-1].startswith("# base_timeout_check"):
                kept.pop()
            continue
        if skipping and (line.startswith(" ") or line.strip() == ""):
            continue
        skipping = False
        kept.append(line)
    while kept and kept[-1].strip() == "":
        kept.pop()
    kept += ["", "# base_timeout_check, %s: the base's own command timeout, %.2f m/s, wheels lifted" % (when, speed),
             "base:",
             "  command_timeout: %.3f  # [s] from the last 0x111 to the base slowing by itself" % result["command_timeout"],
             "  time_to_stop: %.3f     # [s] from the last 0x111 to its feedback showing zero" % result["time_to_stop"],
             "  measured: \"%s\"" % when]
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(kept) + "\n")
    os.replace(tmp, path)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="base_timeout_check", description=__doc__.split("\n\n")[0])
    ap.add_argument("--wheels-lifted", action="store_true", help="required: the base's wheels are off the ground")
    ap.add_argument("--walker", required=True, help="the walker file to write the result into (config/walker/*.yaml)")
    ap.add_argument("--device", default="can0", help="the SocketCAN interface (default can0)")
    ap.add_argument("--speed", type=float, default=0.2, help="[m/s] the speed it drives at (default 0.2)")
    ap.add_argument("--interface", choices=("socketcan", "unix"), default="socketcan", help=argparse.SUPPRESS)
    ap.add_argument("--wire", default="ranger", help=argparse.SUPPRESS)  # the simulated base's wire (the test)
    a = ap.parse_args(argv)
    if not a.wheels_lifted:
        print("base_timeout_check: REFUSED: this drives the base at %.2f m/s and then lets it run on until its own "
              "timeout. Lift the wheels off the ground first, then run again with --wheels-lifted." % a.speed)
        return 2
    if not 0.05 < a.speed <= 0.5:
        ap.error("--speed is in (0.05, 0.5] m/s")
    if not os.path.isfile(a.walker):
        ap.error("no walker file %s (copy config/walker/default.yaml and measure your mounts first)" % a.walker)
    other = base_driver_running()
    if other:
        print("base_timeout_check: REFUSED: %s drives the base (it publishes base/interface): stop walker.launch "
              "first, two programs must not command one base" % other)
        return 2
    probe = probe_path()
    if not probe:
        print("base_timeout_check: base_timeout_probe is not built (scripts/build.sh)")
        return 1
    cmd = [probe, "--interface", a.interface, "--device", a.device, "--wire", a.wire, "--speed", str(a.speed)]
    print("base_timeout_check: driving at %.2f m/s for 2 s, then silence" % a.speed, flush=True)
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    result = parse(r.stdout)
    if r.returncode != 0 or not {"command_timeout", "time_to_stop"} <= set(result):
        print("base_timeout_check: no measurement: %s" % (r.stderr.strip() or r.stdout.strip()))
        return 1
    when = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    print("base_timeout_check: the base's own command timeout %.3f s; it stood still %.3f s after the last frame "
          "(from %.2f m/s)" % (result["command_timeout"], result["time_to_stop"], result["cruise"]))
    write_walker_file(a.walker, result, a.speed, when)
    print("base_timeout_check: written into %s (base: command_timeout, time_to_stop, measured)" % a.walker)
    return 0


if __name__ == "__main__":
    sys.exit(main())
