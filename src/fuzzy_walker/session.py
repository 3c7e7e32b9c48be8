#!/usr/bin/env python3
"""A guided session of the paper's protocol with one participant on the running walker (walker.launch).

  rosrun fuzzy_walker session --participant P07 --side right [--tasks S,SL,SR] [--reps 5] [--out-root DIR]
  rosrun fuzzy_walker session --resume DIR          continue an interrupted session where it stopped
  rosrun fuzzy_walker session --report DIR          write the session's report again from its folder alone

For the experimenter standing next to the participant. It walks through
1. Experiment 1: every task x repetition with the conventional controller (CC), one bag per trial;
2. the participant's comfort rating (Likert 1-5) for that block;
3. the analysis `calibrate` runs (Tables I and II, the terms) and the profile, or the reason it is refused;
4. after confirmation, the profile loaded into the running fuzzy controller and the fuzzy law switched on
   (dynamic_reconfigure), then Experiment 2 with it (PC), and its rating;
5. the report: Tables I-III, motion, safety, the ratings, heading / torque / path figures (report.md).
Keys: s start a trial (only when `preflight` passes), e end it, a abort it (discarded, with a reason),
then k keep, r redo (this attempt is set aside with a reason and the trial comes again) or d discard;
q quit (resume later with --resume). The session folder holds a participant id, never a name.
Exit status: 0 done (or quit between trials), 2 bad usage, 3 the calibration refused, 4 the recording failed
(disk full, recorder gone; everything written before is intact), 5 the graph is not there or not ready,
130 interrupted (the trial under way is marked and comes again on --resume).
"""
import argparse
import json
import os
import re
import sys
import time

from fuzzy_walker import analysis, calibration, graph, report, tables, topics, walker_client
from fuzzy_walker.controllers import CONVENTIONAL, fuzzy_params
from fuzzy_walker.keys import Quit, ScriptKeys, TerminalKeys
from fuzzy_walker.manifest import CONTROLLERS, Manifest
from fuzzy_walker.recording import ROSBAG_FLOOR_MB, Recorder
from fuzzy_walker.runfolder import RecordingFailed, free_mb, new_run_folder, write_atomic

TASK_NAMES = {"S": "straight 5 m", "SL": "straight 4 m then left turn", "SR": "straight 4 m then right turn"}
PARTICIPANT = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_-]{0,31}$")
EXIT_OK, EXIT_USAGE, EXIT_REFUSED, EXIT_RECORDING, EXIT_GRAPH, EXIT_INTERRUPTED = 0, 2, 3, 4, 5, 130
DEFAULT_MIN_FREE_MB = 2000  # [MB] no trial starts, and a running one stops, below this much free disk
END_MARK_DELIVERY = 0.3  # [s, wall] for the end mark to reach the recorder before it stops
PREFLIGHT_TRIES = 5  # a scripted experimenter asks preflight again this often, PREFLIGHT_PAUSE [s] apart
PREFLIGHT_PAUSE = 2.0


class Session:
    """The protocol's steps with one participant, on the running graph, kept in the session's manifest."""

    def __init__(self, manifest, keys_factory):
        """keys_factory(monitor): the experimenter's keys, given the walker's status (walker_client.WalkerMonitor)."""
        self.m = manifest
        self.folder = manifest.folder
        self.side = manifest.data["side"]
        import rospy
        from std_msgs.msg import String
        self.rospy, self.String = rospy, String
        rospy.init_node("session", anonymous=True, disable_signals=True)
        self.monitor = walker_client.WalkerMonitor()
        # Not latched: a latched topic hands its last message to every new subscriber, so each trial's recorder
        # would open its bag with the previous trial's end mark. The start mark goes out once the trial's
        # recorder is connected instead (Recorder's publisher argument).
        self.events = rospy.Publisher("session/event", String, queue_size=5)
        self.keys = keys_factory(self.monitor)
        self.recorder = None
        self.attempt = None

    def say(self, text):
        print(text, flush=True)

    # -------------------------------------------------------------- checks
    def check_graph(self):
        side = self.rospy.get_param("profile/side", None)
        if side != self.side:
            raise RuntimeError("the running graph's working arm (profile/side) is %r, this session's is %r: start "
                               "walker.launch with the participant's profile or side:=%s" % (side, self.side, self.side))

    def publish(self, event):
        """A mark on session/event (JSON), for the bag and the simulated participant."""
        self.events.publish(self.String(data=json.dumps(event, sort_keys=True)))

    def set_controller(self, experiment):
        """Experiment 1: the paper's conventional controller; 2: the fuzzy law with the session's profile."""
        if experiment == 1:
            params, law = CONVENTIONAL, "admittance"
        else:
            params, law = fuzzy_params(self.m.data["calibration"]["profile"]), "fuzzy"
        walker_client.use_controller(params, law, self.monitor)
        self.say("session: controller in force: %s" % law)

    # -------------------------------------------------------------- trials
    def run(self):
        self.check_graph()
        current = None
        while True:
            item = self.m.next_item()
            exp = item["experiment"] if item else 3
            if exp >= 2:  # each block's rating once it is over (also after a resume)
                self.likert("CC")
            if exp == 2 and self.m.data["calibration"] is None and not self.calibrate():
                return EXIT_REFUSED
            if item is None:
                break
            if exp != current:
                self.set_controller(exp)
                current = exp
            self.trial(item)
        if self.m.kept(2):
            self.likert("PC")
        self.m.data["phase"] = "done"
        self.m.save()
        text = report.write_session_report(self.folder)
        self.say(text)
        self.say("session: done; report %s" % os.path.join(self.folder, "report.md"))
        return EXIT_OK

    def trial(self, item):
        attempts = self.m.attempts_of(item["id"])
        n_exp = sum(1 for i in self.m.data["plan"] if i["experiment"] == item["experiment"])
        pos = [i["id"] for i in self.m.data["plan"] if i["experiment"] == item["experiment"]].index(item["id"]) + 1
        self.say("\nNext: %s (%s), repetition %d of %d, %s  [Experiment %d, trial %d of %d%s]" % (
            item["task"], TASK_NAMES[item["task"]], item["repetition"], self.m.data["repetitions"],
            CONTROLLERS[item["controller"]], item["experiment"], pos, n_exp,
            ", attempt %d" % (len(attempts) + 1) if attempts else ""))
        while True:
            key = self.keys.choose("[s] start the trial   [q] quit (resume later)", "sq")
            if key == "q":
                raise Quit("the experimenter quit")
            need = self.m.data["options"]["min_free_mb"]
            if free_mb(self.folder) < need:
                raise RecordingFailed("%.0f MB free in %s, below --min-free-mb %d: free some space, then --resume"
                                      % (free_mb(self.folder), self.folder, need))
            for _ in range(PREFLIGHT_TRIES if self.keys.scripted else 1):
                ok, out = walker_client.run_preflight(self.m.data["options"].get("preflight", ""))
                if ok:
                    break
                self.say(out.rstrip() + "\nsession: the trial cannot start while preflight fails")
                time.sleep(PREFLIGHT_PAUSE if self.keys.scripted else 0.0)
            if ok:
                try:  # nobody on the handle yet: the participant takes it once the walker is armed
                    walker_client.arm(tare=True, wait=5.0)
                    self.say("session: ARMED: the participant may take the handle")
                    break
                except RuntimeError as e:
                    self.say("session: %s" % str(e).replace("; ", "\n  "))
        self.record(item, len(attempts) + 1)

    def record(self, item, number):
        name = "%s_a%d.bag" % (item["id"], number)
        path = os.path.join(self.folder, "bags", name)
        self.recorder = Recorder(path, topics.session_bag(self.m.data["options"].get("record_skeleton")), "session",
                                 publisher=self.events)
        a = dict(item, attempt=number, bag=os.path.join("bags", name), status="recording", notes="", reason="",
                 start=self.rospy.Time.now().to_sec(), end=None,
                 profile=(self.m.data["calibration"] or {}).get("file") if item["experiment"] == 2 else None)
        self.attempt = a
        self.m.data["attempts"].append(a)
        self.m.save()
        meta = {"event": "start", "session": os.path.basename(self.folder), "participant": self.m.data["participant"],
                "side": self.side,
                "experiment": item["experiment"], "controller": item["controller"], "task": item["task"],
                "repetition": item["repetition"], "attempt": number, "profile": a["profile"], "stamp": a["start"]}
        self.publish(meta)
        self.say("RECORDING %s -> %s" % (item["id"], a["bag"]))
        with self.recorder.watched(self.m.data["options"]["min_free_mb"]):
            key = self.keys.choose("[e] end the trial   [a] abort it (discarded)", "ea")
        self.disarm()
        a["end"] = self.rospy.Time.now().to_sec()
        notes = self.keys.text("notes (no names; - for none):")
        self.publish(dict(meta, event="end", stamp=a["end"], notes=notes))
        time.sleep(END_MARK_DELIVERY)
        closed = self.recorder.stop()
        self.recorder = None
        a["notes"] = notes
        if not closed:
            a["status"], a["reason"] = "failed", "rosbag record left no bag"
            self.m.save()
            raise RecordingFailed("the recorder left no bag for %s (see %s.log)" % (item["id"], path))
        if key == "a":
            a["status"], a["reason"] = "aborted", self.keys.text("why was it aborted?") or "aborted"
            self.say("aborted: the trial comes again")
        else:
            key = self.keys.choose("[k] keep   [r] redo (this attempt set aside)   [d] discard the trial", "krd",
                                   live=False)
            if key == "k":
                a["status"] = "done"
            elif key == "r":
                a["status"], a["reason"] = "redo", self.keys.text("why redo it?") or "redo"
            else:
                a["status"], a["reason"] = "discarded", self.keys.text("why discard it?") or "discarded"
        self.m.save()
        self.attempt = None
        self.say("%s: %s%s" % (item["id"], a["status"], " (%s)" % a["reason"] if a["reason"] else ""))

    def disarm(self):
        """The walker disarmed (it stops, and stays still until armed for the next trial)."""
        try:
            walker_client.disarm()
            self.say("session: disarmed")
        except (RuntimeError, self.rospy.ROSException) as e:
            self.say("session: COULD NOT DISARM THE WALKER (%s): engage the e-stop" % e)

    def abandon(self, status, reason):
        """The trial under way ends here (interrupt, failure): the walker disarmed, its bag closed, the attempt
        marked, the manifest written if the disk still lets it."""
        if self.attempt is not None:
            self.disarm()
        if self.recorder is not None:
            self.recorder.stop()
            self.recorder = None
        if self.attempt is not None:
            self.attempt["status"], self.attempt["reason"] = status, reason
            self.attempt["end"] = self.rospy.Time.now().to_sec()
            self.attempt = None
            try:
                self.m.save()
            except RecordingFailed as e:
                self.say("session: %s (the manifest keeps its previous version; --resume marks the trial)" % e)

    # -------------------------------------------------------------- between the experiments
    def likert(self, ctrl):
        if ctrl in self.m.data["likert"]:
            return
        while True:
            v = self.keys.text("Comfort with the %s, the participant's rating 1 (very uncomfortable) - 5 (very "
                               "comfortable):" % CONTROLLERS[ctrl])
            if v in ("1", "2", "3", "4", "5"):
                break
            self.say("a whole number 1-5, please")
        self.m.data["likert"][ctrl] = int(v)
        self.m.save()

    def calibrate(self):
        """Experiment 1 analysed as `calibrate` does; the profile written or the reason it is refused (False); after
        confirmation, Experiment 2 runs with it (set_controller loads it)."""
        opts = self.m.data["options"]
        bags = [os.path.join(self.folder, a["bag"]) for a in self.m.kept(1)]
        self.say("\n== Experiment 1 complete: %d trial(s) kept; the analysis (%s widths, %s torque)" % (
            len(bags), opts["width_rule"], opts["torque_source"]))
        try:
            if not bags:
                raise analysis.AnalysisError("no Experiment-1 trial was kept")
            result = analysis.analyse(analysis.read_sessions(bags), side=self.side)
            self.say(tables.format_table1({self.m.data["participant"]: result}))
            self.say(tables.format_table2({self.m.data["participant"]: result}))
            self.say(tables.format_terms({self.m.data["participant"]: result}))
            prof = calibration.profile_from(result, opts["width_rule"], opts["torque_source"])
        except analysis.AnalysisError as e:
            self.m.data["phase"] = "refused"
            self.m.data["refusal"] = str(e)
            self.m.save()
            self.say("session: the calibration is refused, so there is no Experiment 2: %s" % e)
            return False
        path = os.path.join(self.folder, "profile.yaml")
        write_atomic(path, calibration.profile_yaml(prof, "session %s, Experiment 1 (%d trials)" % (
            self.m.data["participant"], len(bags)), opts["width_rule"]))
        self.say("session: profile written: %s" % path)
        key = self.keys.choose("[y] load this profile into the running controller and start Experiment 2   "
                               "[q] stop here (resume later)", "yq", live=False)
        if key == "q":
            self.m.data["phase"] = "calibrated"
            self.m.save()
            raise Quit("stopped after the calibration")
        self.m.data["calibration"] = {"file": "profile.yaml", "profile": prof, "width_rule": opts["width_rule"],
                                      "torque_source": opts["torque_source"]}
        self.m.data["phase"] = "experiment2"
        self.m.save()
        return True


# ------------------------------------------------------------------ entry point

def main(argv=None):
    ap = argparse.ArgumentParser(prog="session", description=__doc__.split("\n\n")[0])
    ap.add_argument("--participant", help="participant id (letters, digits, - and _; never a name)")
    ap.add_argument("--side", choices=("right", "left"), help="the working arm")
    ap.add_argument("--tasks", default="S,SL,SR", help="comma-separated: S, SL, SR (default all three)")
    ap.add_argument("--reps", type=int, default=5, help="repetitions per task (default 5, the paper's)")
    ap.add_argument("--out-root", default=os.path.join(os.getcwd(), "fuzzy_walker_sessions"))
    ap.add_argument("--resume", metavar="DIR", help="continue the session in DIR")
    ap.add_argument("--report", metavar="DIR", help="write DIR's report again from its folder and exit")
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
    if a.report:
        print(report.write_session_report(os.path.abspath(a.report)))
        return EXIT_OK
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
        no_terminal()
        n = manifest.mark_interrupted()
        if n:
            print("session: %d interrupted trial(s) marked; they come again" % n)
    else:
        if not a.participant or not PARTICIPANT.match(a.participant):
            ap.error("--participant is an id of letters, digits, - and _ (at most 32), never a name")
        if not a.side:
            ap.error("--side is required")
        tasks = [t.strip().upper() for t in a.tasks.split(",") if t.strip()]
        if not tasks or any(t not in TASK_NAMES for t in tasks) or len(set(tasks)) < len(tasks):
            ap.error("--tasks are distinct ones of S, SL, SR")
        if not 1 <= a.reps <= 20:
            ap.error("--reps is 1-20")
        if a.min_free_mb < ROSBAG_FLOOR_MB:
            ap.error("--min-free-mb is at least %d: below 1 GiB free, ROS 1's rosbag record stops by itself"
                     % ROSBAG_FLOOR_MB)
        options = {"width_rule": a.width_rule, "torque_source": a.torque_source, "record_skeleton": a.record_skeleton,
                   "min_free_mb": a.min_free_mb, "preflight": a.preflight}
        no_terminal()
        folder = new_run_folder(os.path.abspath(a.out_root), a.participant, subfolders=("bags",))
        manifest = Manifest.create(folder, a.participant, a.side, tasks, a.reps, options)
    print("session: %s" % folder, flush=True)
    if not graph.wait_master(timeout=0):
        import rosgraph
        print("session: no ROS master at %s: start the walker (roslaunch fuzzy_walker walker.launch)"
              % rosgraph.get_master_uri())
        return EXIT_GRAPH

    def keys(monitor):
        return ScriptKeys(a.script, monitor.status, monitor.wait_idle) if a.script else TerminalKeys(monitor.status)

    graph.interrupt_on_signals()
    s = Session(manifest, keys)
    try:
        return s.run()
    except Quit as e:
        print("session: %s; continue with: rosrun fuzzy_walker session --resume %s" % (e, folder))
        return EXIT_OK
    except KeyboardInterrupt:
        s.abandon("interrupted", "the session was interrupted during this trial")
        print("\nsession: interrupted; continue with --resume %s" % folder)
        return EXIT_INTERRUPTED
    except RecordingFailed as e:
        s.abandon("failed", str(e))
        print("session: stopped: %s. Everything recorded before is intact; --resume %s continues" % (e, folder))
        return EXIT_RECORDING
    except RuntimeError as e:
        s.abandon("failed", str(e))
        print("session: stopped: %s" % e)
        return EXIT_GRAPH


if __name__ == "__main__":
    sys.exit(main())
