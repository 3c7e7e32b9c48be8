#!/usr/bin/env python3
"""A guided session of the paper's protocol with one participant on the running walker (walker.launch).

  rosrun fuzzy_walker session --participant P07 [--side right] [--tasks S,SL,SR] [--reps 5] [--order pc-cc]
                              [--out-root DIR]
  rosrun fuzzy_walker session --resume DIR [--tasks ..] [--reps N]   continue where it stopped (trimmed: optional)
  rosrun fuzzy_walker session --report DIR          write the session's report again from its folder alone
  rosrun fuzzy_walker session --command KEY|stop|"note TEXT"|"event TYPE SEVERITY ACTION"   from a second terminal
  rosrun fuzzy_walker session --cohort DIR... --out DIR   the cohort report over several session folders

For the experimenter standing next to the participant (doc/session.md: the protocol, the keys table). It checks
the working side (the graph's profile/side; --side only checks it) and the readiness checklist, then walks
through Experiment 1 (CC), the comfort rating, the calibration, Experiment 2 (PC) with the profile loaded, its
rating, and the report (--order cc-pc / pc-cc: Experiment 1 only calibrates, and Experiment 2 runs a CC and a PC
block in that order, each rated). The walker is armed at `s` (after preflight passes) and disarmed at the end of every
trial, at every stop key (a, space, Esc, the presenter's b or .), at q, Ctrl-C, SIGTERM, SIGHUP and when the tool
fails. The session folder holds a participant id, never a name.
Exit status: 0 done (or quit between trials), 1 the tool failed (walker disarmed), 2 bad usage, 3 the calibration
refused (resumable unless ended), 4 the recording failed (disk full, recorder gone; everything written before is
intact), 5 the graph is not there or not ready, 6 the readiness checklist not passed, 130 interrupted (the trial
under way is marked and comes again on --resume).
"""
import argparse
import hashlib
import os
import re
import signal
import subprocess
import sys
import traceback

from fuzzy_walker import calibration, graph, report
from fuzzy_walker.keys import Quit, ScriptKeys, TerminalKeys
from fuzzy_walker.manifest import ORDERS, Manifest
from fuzzy_walker.recording import ROSBAG_FLOOR_MB
from fuzzy_walker.runfolder import RecordingFailed, new_run_folder, write_atomic

from fuzzy_walker.session_runner import (  # noqa: F401  (the exit codes are the command line's too)
    DEFAULT_MIN_FREE_MB, DEFAULT_REST_EVERY, EXIT_FAILED, EXIT_GRAPH, EXIT_INTERRUPTED, EXIT_NOT_READY, EXIT_OK,
    EXIT_RECORDING, EXIT_REFUSED, EXIT_USAGE, NotReady, PARTICIPANT, Refused, Session, TASK_NAMES, now_iso)


# ------------------------------------------------------------------ what the graph was started with


def software_version():
    """`git describe` of the package's source, or why there is none."""
    here = os.path.dirname(os.path.abspath(__file__))
    p = subprocess.run(["git", "-C", here, "describe", "--always", "--dirty", "--tags"], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    return p.stdout.strip() if p.returncode == 0 else "unknown (not a git checkout)"


def launch_record(folder):
    """The running graph's roslaunch command line (read from /proc: roslaunch on this host), the walker file it
    used (walker:=, or walker.launch's default) copied into the folder as walker.yaml, and the software version."""
    import rosgraph
    import xmlrpc.client
    out = {"version": software_version(), "launch": None, "walker_file": None}
    try:
        uris = rosgraph.Master("/session").getParam("/roslaunch/uris")
        for uri in uris.values():
            pid = xmlrpc.client.ServerProxy(uri).get_pid()[2]
            with open("/proc/%d/cmdline" % pid) as f:
                argv = [x for x in f.read().split("\0") if x]
            at = [i for i, x in enumerate(argv) if os.path.basename(x) == "roslaunch"]
            out["launch"] = argv[at[0] + 1:] if at else argv  # the arguments after roslaunch itself
            break
    except Exception as e:  # another host, no roslaunch: the record says so
        out["launch"] = "unknown (%s)" % e
    if isinstance(out["launch"], list):
        given = [x.split(":=", 1)[1] for x in out["launch"] if x.startswith("walker:=")]
        try:
            import rospkg
            path = given[0] if given else os.path.join(rospkg.RosPack().get_path("fuzzy_walker"), "config", "walker",
                                                       "default.yaml")
            text = open(path).read()
            write_atomic(os.path.join(folder, "walker.yaml"), text)
            out["walker_file"] = {"path": path, "sha256": hashlib.sha256(text.encode()).hexdigest(),
                                  "copy": "walker.yaml"}
        except Exception as e:  # rospkg's or the file's: the record says so
            out["walker_file"] = "unknown (%s)" % e
    return out


def graph_side():
    """profile/side of the running graph, or None."""
    import rosgraph
    try:
        return rosgraph.Master("/session").getParam("/profile/side")
    except Exception:
        return None


def send_command(text):
    """`session --command`: text to the running session's session/command; the exit status."""
    import rospy
    from fuzzy_walker.srv import SessionCommand
    rospy.init_node("session_command", anonymous=True, disable_signals=True)
    try:
        rospy.wait_for_service("session/command", 5.0)
        r = rospy.ServiceProxy("session/command", SessionCommand)(text)
    except (rospy.ROSException, rospy.ServiceException) as e:
        print("session: no session is running (%s)" % e)
        return EXIT_GRAPH
    print("session: %s" % r.message)
    return EXIT_OK if r.accepted else EXIT_USAGE


# ------------------------------------------------------------------ entry point


def main(argv=None):
    ap = argparse.ArgumentParser(prog="session", description=__doc__.split("\n\n")[0])
    ap.add_argument("--participant", help="participant id (letters, digits, - and _; never a name)")
    ap.add_argument("--id-pattern", help="the site's pattern for participant ids (a regular expression the whole "
                                         "id must match, e.g. 'P\\d\\d')")
    ap.add_argument("--side", choices=("right", "left"), help="a check: the working arm is the running graph's "
                                                               "profile/side, and the tool stops if it differs")
    ap.add_argument("--tasks", help="comma-separated: S, SL, SR (default all three; with --resume: trims the plan)")
    ap.add_argument("--reps", type=int, help="repetitions per task (default 5, the paper's; with --resume: trims)")
    ap.add_argument("--order", choices=ORDERS,
                    help="the controllers' order: paper (default: Experiment 1 CC, which calibrates, then PC), or "
                         "counterbalanced, cc-pc / pc-cc (CC calibrates, then a CC and a PC block in that order; "
                         "alternate them across participants)")
    ap.add_argument("--rest-every", type=int, default=DEFAULT_REST_EVERY,
                    help="offer a rest after this many trials of a block (default %d; 0: only between the blocks)"
                         % DEFAULT_REST_EVERY)
    ap.add_argument("--out-root", default=os.path.join(os.getcwd(), "fuzzy_walker_sessions"))
    ap.add_argument("--resume", metavar="DIR", help="continue the session in DIR")
    ap.add_argument("--report", metavar="DIR", help="write DIR's report again from its folder and exit")
    ap.add_argument("--command", metavar="TEXT", help="send TEXT to the running session and exit (doc/session.md)")
    ap.add_argument("--cohort", metavar="DIR", nargs="+", help="the cohort report over these session folders")
    ap.add_argument("--out", help="with --cohort: the folder for the cohort report and the CSV export")
    ap.add_argument("--script", help="the experimenter's keys from this file (tests, demonstrations)")
    ap.add_argument("--width-rule", choices=calibration.WIDTH_RULES, default="spread",
                    help="the calibration's term widths (default spread; paper: a third of the gap)")
    ap.add_argument("--torque-source", choices=calibration.TORQUE_SOURCES, default="grip",
                    help="the torque the fuzzy terms are on (default grip; sensor: the paper's)")
    ap.add_argument("--record-skeleton", action="store_true", help="also record body/skeleton (off: privacy)")
    ap.add_argument("--min-free-mb", type=int, default=DEFAULT_MIN_FREE_MB,
                    help="no trial starts, and a running one stops, below this much free disk [MB] (default %d, "
                         "least %d: rosbag record stops by itself below 1 GiB)" % (DEFAULT_MIN_FREE_MB, ROSBAG_FLOOR_MB))
    ap.add_argument("--preflight", default="", help="arguments for preflight, e.g. '--ft-rate 1000 --duration 2'")
    a = ap.parse_args(argv)

    def no_terminal():
        if not a.script and not sys.stdin.isatty():
            ap.error("the experimenter's keys come from a terminal, or from a file with --script")

    def tasks_and_reps():
        tasks = [t.strip().upper() for t in (a.tasks or "S,SL,SR").split(",") if t.strip()]
        if not tasks or any(t not in TASK_NAMES for t in tasks) or len(set(tasks)) < len(tasks):
            ap.error("--tasks are distinct ones of S, SL, SR")
        reps = 5 if a.reps is None else a.reps
        if not 1 <= reps <= 20:
            ap.error("--reps is 1-20")
        return tasks, reps
    if a.report:
        print(report.write_session_report(os.path.abspath(a.report)))
        return EXIT_OK
    if a.cohort:
        from fuzzy_walker import cohort
        if not a.out:
            ap.error("--cohort needs --out DIR")
        try:
            print(cohort.write_cohort_report([os.path.abspath(x) for x in a.cohort], os.path.abspath(a.out)))
        except (cohort.CohortError, OSError, ValueError) as e:
            print("session: no cohort report: %s" % e)
            return EXIT_USAGE
        return EXIT_OK
    if a.command:
        return send_command(a.command)
    if not 0 <= a.rest_every <= 100:
        ap.error("--rest-every is 0-100")

    def no_master():
        if graph.wait_master(timeout=0):
            return False
        import rosgraph
        print("session: no ROS master at %s: start the walker (roslaunch fuzzy_walker walker.launch)"
              % rosgraph.get_master_uri())
        return True
    if a.resume:
        folder = os.path.abspath(a.resume)
        try:
            manifest = Manifest.load(folder)
        except (OSError, ValueError) as e:
            ap.error("cannot resume %s: %s" % (a.resume, e))
        if manifest.data["phase"] in ("done", "refused"):
            print("session: %s is %s; nothing to resume (--report writes its report again)" % (
                folder, manifest.data["phase"]))
            return EXIT_OK if manifest.data["phase"] == "done" else EXIT_REFUSED
        if a.order and a.order != manifest.data["order"]:
            ap.error("--order: the session's order is %s, fixed when it was created" % manifest.data["order"])
        no_terminal()
        if no_master():
            return EXIT_GRAPH
        n = manifest.mark_interrupted()
        if n:
            print("session: %d interrupted trial(s) marked; they come again" % n)
        if a.tasks or a.reps is not None:
            tasks, reps = tasks_and_reps()
            n = manifest.trim(tasks, reps, "trimmed at resume (--tasks %s --reps %d)" % (",".join(tasks), reps))
            print("session: the plan trimmed: %d trial(s) skipped" % n)
        manifest.data["options"]["rest_every"] = a.rest_every
    else:
        pattern = a.id_pattern
        if pattern:
            try:
                re.compile(pattern)
            except re.error as e:
                ap.error("--id-pattern is not a regular expression: %s" % e)
        if not a.participant or not PARTICIPANT.match(a.participant):
            ap.error("--participant is an id of letters, digits, - and _ (at most 32), never a name")
        if pattern and not re.fullmatch(pattern, a.participant):
            ap.error("--participant %r does not match the site's id pattern %r: ids, never names"
                     % (a.participant, pattern))
        tasks, reps = tasks_and_reps()
        if a.min_free_mb < ROSBAG_FLOOR_MB:
            ap.error("--min-free-mb is at least %d: below 1 GiB free, ROS 1's rosbag record stops by itself"
                     % ROSBAG_FLOOR_MB)
        no_terminal()
        if no_master():
            return EXIT_GRAPH
        side = graph_side()
        if side not in ("right", "left"):
            print("session: the running graph has no working arm (profile/side = %r): start walker.launch with the "
                  "participant's profile or side:=right|left" % side)
            return EXIT_GRAPH
        if a.side and a.side != side:
            print("session: --side %s, but the running graph's working arm (profile/side) is %s: restart "
                  "walker.launch with side:=%s, or check the participant" % (a.side, side, a.side))
            return EXIT_GRAPH
        options = {"width_rule": a.width_rule, "torque_source": a.torque_source, "record_skeleton": a.record_skeleton,
                   "min_free_mb": a.min_free_mb, "preflight": a.preflight, "rest_every": a.rest_every,
                   "id_pattern": pattern}
        folder = new_run_folder(os.path.abspath(a.out_root), a.participant, subfolders=("bags",))
        manifest = Manifest.create(folder, a.participant, side, tasks, reps, options, a.order or "paper")
        print("session: working arm %s (the running graph's profile/side)" % side)
    manifest.data.setdefault("graphs", []).append(dict(launch_record(folder), time=now_iso()))
    manifest.save()
    print("session: %s" % folder, flush=True)

    def keys(monitor, on_stop):
        if a.script:
            return ScriptKeys(a.script, monitor.status, monitor.wait_idle, monitor.wait_moving, on_stop)
        return TerminalKeys(monitor.status, on_stop)

    graph.interrupt_on_signals()
    signal.signal(signal.SIGHUP, signal.getsignal(signal.SIGINT))  # a closed terminal stops as Ctrl-C does
    s = None
    try:
        s = Session(manifest, keys)
        return s.run()
    except Refused as e:
        print("session: %s; more Experiment-1 trials or the end: rosrun fuzzy_walker session --resume %s"
              % (e, folder))
        return EXIT_REFUSED
    except NotReady as e:
        print("session: %s; when ready: rosrun fuzzy_walker session --resume %s" % (e, folder))
        return EXIT_NOT_READY
    except Quit as e:
        print("session: %s; continue with: rosrun fuzzy_walker session --resume %s" % (e, folder))
        return EXIT_OK
    except KeyboardInterrupt:
        if s is not None:
            s.abandon("interrupted", "the session was interrupted during this trial")
        print("\nsession: interrupted; continue with --resume %s" % folder)
        return EXIT_INTERRUPTED
    except RecordingFailed as e:
        s.abandon("failed", str(e))
        print("session: stopped: %s. Everything recorded before is intact; --resume %s continues" % (e, folder))
        return EXIT_RECORDING
    except RuntimeError as e:
        if s is not None:
            s.abandon("failed", str(e))
        print("session: stopped: %s" % e)
        return EXIT_GRAPH
    except Exception:  # a bug: the walker disarmed first, then the trace
        if s is not None:
            s.abandon("failed", "the session tool failed")
        traceback.print_exc()
        print("session: the tool failed (the walker is disarmed); --resume %s continues" % folder)
        return EXIT_FAILED
    finally:
        if s is not None and s.keys is not None:
            s.keys.close()


if __name__ == "__main__":
    sys.exit(main())
