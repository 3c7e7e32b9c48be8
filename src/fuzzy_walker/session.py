#!/usr/bin/env python3
"""A guided session of the paper's protocol with one participant on the running walker (walker.launch).

  rosrun fuzzy_walker session --participant P07 [--side right] [--tasks S,SL,SR] [--reps 5] [--out-root DIR]
  rosrun fuzzy_walker session --resume DIR [--tasks ..] [--reps N]   continue where it stopped (trimmed: optional)
  rosrun fuzzy_walker session --report DIR          write the session's report again from its folder alone
  rosrun fuzzy_walker session --command KEY|stop|"note TEXT"|"event TYPE SEVERITY ACTION"   from a second terminal
  rosrun fuzzy_walker session --cohort DIR... --out DIR   the cohort report over several session folders

For the experimenter standing next to the participant (doc/session.md: the protocol, the keys table). It checks
the working side (the graph's profile/side; --side only checks it) and the readiness checklist, then walks
through Experiment 1 (CC), the comfort rating, the calibration, Experiment 2 (PC) with the profile loaded, its
rating, and the report. The walker is armed at `s` (after preflight passes) and disarmed at the end of every
trial, at every stop key (a, space, Esc, the presenter's b or .), at q, Ctrl-C, SIGTERM, SIGHUP and when the tool
fails. The session folder holds a participant id, never a name.
Exit status: 0 done (or quit between trials), 1 the tool failed (walker disarmed), 2 bad usage, 3 the calibration
refused (resumable unless ended), 4 the recording failed (disk full, recorder gone; everything written before is
intact), 5 the graph is not there or not ready, 6 the readiness checklist not passed, 130 interrupted (the trial
under way is marked and comes again on --resume).
"""
import argparse
import datetime
import hashlib
import json
import os
import re
import shlex
import signal
import subprocess
import sys
import textwrap
import threading
import time
import traceback

from fuzzy_walker import analysis, calibration, graph, report, tables, topics, walker_client
from fuzzy_walker.controllers import CONVENTIONAL, fuzzy_params
from fuzzy_walker.keys import Quit, ScriptKeys, TerminalKeys, is_stop
from fuzzy_walker.manifest import CONTROLLERS, Manifest
from fuzzy_walker.recording import ROSBAG_FLOOR_MB, Recorder
from fuzzy_walker.runfolder import RecordingFailed, free_mb, new_run_folder, write_atomic

TASK_NAMES = {"S": "straight 5 m", "SL": "straight 4 m then left turn", "SR": "straight 4 m then right turn"}
PARTICIPANT = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_-]{0,31}$")
EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_REFUSED, EXIT_RECORDING, EXIT_GRAPH, EXIT_NOT_READY, EXIT_INTERRUPTED = \
    0, 1, 2, 3, 4, 5, 6, 130
DEFAULT_MIN_FREE_MB = 2000  # [MB] no trial starts, and a running one stops, below this much free disk
DEFAULT_REST_EVERY = 5  # a rest is offered after this many trials of a block (0: only between the blocks)
END_MARK_DELIVERY = 0.3  # [s, wall] for the end mark to reach the recorder before it stops
PREFLIGHT_TRIES = 5  # a scripted experimenter asks preflight again this often, PREFLIGHT_PAUSE [s] apart
PREFLIGHT_PAUSE = 2.0
# the readiness checklist before the sitting's first trial: every answer must be yes
CHECKLIST = (("consent", "the participant's consent is recorded"), ("spotter", "a spotter is present"),
             ("gait_belt", "the gait belt is on"),
             ("estop_tried", "the hardware e-stop was tried (pressed, stopped, released)"))
# the supervisor's limits shown with the checklist (safety_supervisor's parameters, those present)
LIMITS = ("max_linear", "max_angular_dps", "max_push", "max_load", "deadman_force", "fault_linear_decel")
EVENT_TYPES = ("near-fall", "fall", "pain", "fatigue", "device-fault", "other")
SEVERITIES = ("mild", "moderate", "severe")
RATING_REFUSALS = ("unable", "declined")  # a Likert answer may be one of these, with a reason
REMOTE_KEYS = "sekardxqcy"  # the keys a second terminal or the ROS service may send (plus stop)


class Refused(Quit):
    """The calibration was refused and the experimenter stopped there: resumable, exit 3."""


class NotReady(Quit):
    """The readiness checklist was not passed: nothing was armed, exit 6."""


def now_iso():
    return datetime.datetime.now().isoformat(timespec="seconds")


class Session:
    """The protocol's steps with one participant, on the running graph, kept in the session's manifest."""

    def __init__(self, manifest, keys_factory):
        """keys_factory(monitor, on_stop): the experimenter's keys, given the walker's status
        (walker_client.WalkerMonitor) and what a stop key calls first."""
        self.m = manifest
        self.folder = manifest.folder
        self.side = manifest.data["side"]
        import rospy
        from std_msgs.msg import String
        self.rospy, self.String = rospy, String
        self.recorder = None
        self.attempt = None
        self.stop_stamp = None  # [s, ROS time] of the last stop key during the trial under way
        self.stop_lock = threading.Lock()
        self.keys = None
        self.since_rest = 0
        self.pending_action = []  # adverse events of the trial under way whose action is asked after it
        rospy.init_node("session", anonymous=True, disable_signals=True)
        self.monitor = walker_client.WalkerMonitor()
        self.monitor.side = self.side
        # Not latched: a latched topic hands its last message to every new subscriber, so each trial's recorder
        # would open its bag with the previous trial's end mark. The start mark goes out once the trial's
        # recorder is connected instead (Recorder's publisher argument).
        self.events = rospy.Publisher("session/event", String, queue_size=20)
        self.keys = keys_factory(self.monitor, self.stop_walker)
        from fuzzy_walker.srv import SessionCommand
        self.service = rospy.Service("session/command", SessionCommand, self.command)

    def say(self, text):
        try:
            print(text, flush=True)
        except OSError:  # the terminal is gone (SIGHUP): the stop and the manifest go on without it
            pass

    # -------------------------------------------------------------- stop first
    def stop_walker(self, source="key"):
        """A stop key's first action, from whichever thread took it: the walker disarmed (it stops through the
        supervisor's fault deceleration and stays still until armed again); then the mark on session/event."""
        stamp = self.rospy.Time.now().to_sec()
        with self.stop_lock:
            ok = self.disarm(quiet=True)
            if self.attempt is not None and self.stop_stamp is None:
                self.stop_stamp = stamp
        self.publish({"event": "stop", "stamp": stamp, "source": source, "disarmed": ok})
        self.say("session: STOP (%s): %s" % (source, "walker disarmed" if ok else
                                            "COULD NOT DISARM THE WALKER: engage the e-stop"))

    def disarm(self, quiet=False):
        """The walker disarmed (it stops, and stays still until armed for the next trial). True when it is."""
        try:
            walker_client.disarm()
            if not quiet:
                self.say("session: disarmed")
            return True
        except (RuntimeError, self.rospy.ROSException) as e:
            self.say("session: COULD NOT DISARM THE WALKER (%s): engage the e-stop" % e)
            return False

    # -------------------------------------------------------------- checks
    def check_graph(self):
        side = self.rospy.get_param("profile/side", None)
        if side != self.side:
            raise RuntimeError("the running graph's working arm (profile/side) is %r, this session's is %r: start "
                               "walker.launch with the participant's profile or side:=%s" % (side, self.side, self.side))

    def readiness(self):
        """The readiness checklist with the limits in force, stored; NotReady unless every answer is yes."""
        params = self.rospy.get_param("/safety_supervisor", {}) or {}
        limits = {k: params[k] for k in LIMITS if k in params}
        self.say("\n== Readiness (working arm %s). Limits in force:\n%s" % (self.side, textwrap.fill(
            ", ".join("%s %g" % kv for kv in sorted(limits.items())) or "none read", 78, initial_indent="  ",
            subsequent_indent="  ")))
        answers = {}
        for key, question in CHECKLIST:
            answers[key] = self.keys.choose("%s?  [y] yes  [n] no" % question, "yn", live=False) == "y"
        self.m.data["checklists"].append(dict(answers, time=now_iso(), limits=limits))
        self.m.save()
        missing = [q for k, q in CHECKLIST if not answers[k]]
        if missing:
            raise NotReady("not ready (%s); nothing was armed" % "; ".join(missing))

    # -------------------------------------------------------------- marks, events, notes
    def publish(self, event):
        """A mark on session/event (JSON), for the bag and the simulated participant."""
        self.events.publish(self.String(data=json.dumps(event, sort_keys=True)))

    def record_event(self, kind, severity, action, stamp, source):
        """An adverse event: in the manifest (saved at once) and on session/event."""
        a = self.attempt
        e = {"time": now_iso(), "stamp": stamp, "type": kind, "severity": severity, "action": action,
             "trial": a["id"] if a else None, "attempt": a["attempt"] if a else None, "source": source}
        with self.m.lock:
            self.m.data["events"].append(e)
            self.m.save()
        self.publish(dict(e, event="adverse"))
        self.say("session: adverse event recorded: %s, %s, %s" % (kind, severity, action or "-"))

    def adverse_key(self):
        """The event's time at the key, its type and severity by single keys (stop keys still stop); during a trial
        the action taken is asked after the trial, so no line prompt holds the keys while the walker may move."""
        stamp = self.rospy.Time.now().to_sec()
        kind = EVENT_TYPES[int(self.keys.choose("adverse event: " + "  ".join(
            "[%d] %s" % (i + 1, t) for i, t in enumerate(EVENT_TYPES)), "123456", live=False)) - 1]
        sev = SEVERITIES[int(self.keys.choose("severity: [1] mild  [2] moderate  [3] severe", "123", live=False)) - 1]
        if self.attempt is None:
            self.record_event(kind, sev, self.keys.text("action taken:"), stamp, "key")
        else:
            self.record_event(kind, sev, "", stamp, "key")
            self.pending_action.append(self.m.data["events"][-1])

    def ask_pending_actions(self):
        """The action taken for each adverse event of the trial just ended, saved as typed."""
        while self.pending_action:
            e = self.pending_action.pop(0)
            action = self.keys.text("action taken for the %s (%s) during the trial:" % (e["type"], e["severity"]))
            with self.m.lock:
                e["action"] = action
                self.m.save()

    def add_note(self, text):
        """A note to the trial under way or the last one, saved at once."""
        with self.m.lock:
            a = self.attempt or next((x for x in reversed(self.m.data["attempts"]) if x.get("bag")), None)
            if a is None:
                return False
            a["notes"] = "; ".join(x for x in (a.get("notes"), text) if x)
            self.m.save()
        return True

    def command(self, req):
        """session/command: a key (stop keys stop the walker here, first), `note TEXT` or `event TYPE SEVERITY
        ACTION...`, as a second person sends them."""
        from fuzzy_walker.srv import SessionCommandResponse
        words = req.command.strip().split(None, 1)
        if not words:
            return SessionCommandResponse(False, "empty command")
        verb = words[0].lower()
        if verb == "stop" or (len(verb) == 1 and is_stop(verb)):
            self.keys.push("a")
            return SessionCommandResponse(True, "stopped: the walker is disarmed")
        if verb == "note" and len(words) == 2:
            ok = self.add_note(words[1])
            return SessionCommandResponse(ok, "note saved" if ok else "no trial to note yet")
        if verb == "event":
            parts = (words[1] if len(words) == 2 else "").split(None, 2)
            if len(parts) < 2 or parts[0] not in EVENT_TYPES or parts[1] not in SEVERITIES:
                return SessionCommandResponse(False, "event TYPE SEVERITY ACTION: TYPE one of %s, SEVERITY one of %s"
                                              % (", ".join(EVENT_TYPES), ", ".join(SEVERITIES)))
            self.record_event(parts[0], parts[1], parts[2] if len(parts) > 2 else "",
                              self.rospy.Time.now().to_sec(), "remote")
            return SessionCommandResponse(True, "event recorded")
        if len(verb) == 1 and verb in REMOTE_KEYS:
            self.keys.push(verb)
            return SessionCommandResponse(True, "key %s sent" % verb)
        return SessionCommandResponse(False, "unknown command %r (a key of %s, stop, note TEXT, event ...)"
                                      % (req.command, REMOTE_KEYS))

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
        self.disarm()  # the sitting starts disarmed, whatever the graph was left in
        self.readiness()
        current = None
        while True:
            item = self.m.next_item()
            exp = item["experiment"] if item else 3
            if exp >= 2:  # each block's rating and rest once it is over (also after a resume)
                self.likert("CC")
                if "CC" not in self.m.data.setdefault("block_rests", []):
                    self.offer_rest("between the blocks", block="CC")
            if exp == 2 and self.m.data["calibration"] is None:
                got = self.calibrate()
                if got is False:
                    return EXIT_REFUSED
                if got is None:  # more Experiment-1 trials
                    continue
            if item is None:
                break
            if exp != current:
                self.set_controller(exp)
                current = exp
                self.since_rest = 0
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
        block = [i["id"] for i in self.m.data["plan"] if i["experiment"] == item["experiment"]]
        every = self.m.data["options"].get("rest_every", 0)
        if every and self.since_rest >= every:
            self.offer_rest("after %d trials" % self.since_rest)
        self.say("\nNext: %s (%s), repetition %d of %d, %s\n  [Experiment %d, trial %d of %d%s]" % (
            item["task"], TASK_NAMES[item["task"]], item["repetition"], self.m.data["repetitions"],
            CONTROLLERS[item["controller"]], item["experiment"], block.index(item["id"]) + 1, len(block),
            ", attempt %d" % (len(attempts) + 1) if attempts else ""))
        while True:
            key = self.keys.choose("[s] start the trial  [x] end this block  [v] adverse event  [q] quit", "sxvq")
            if key == "q":
                self.disarm(quiet=True)
                raise Quit("the experimenter quit")
            if key == "v":
                self.adverse_key()
                continue
            if key == "x":
                why = self.keys.text("why end Experiment %d here?" % item["experiment"]) or "ended early"
                n = self.m.skip_rest_of(item["experiment"], "block ended early: " + why)
                self.say("session: Experiment %d ended early; %d trial(s) skipped (%s)" % (item["experiment"], n, why))
                return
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
        self.since_rest += 1

    def record(self, item, number):
        name = "%s_a%d.bag" % (item["id"], number)
        path = os.path.join(self.folder, "bags", name)
        self.recorder = Recorder(path, topics.session_bag(self.m.data["options"].get("record_skeleton")), "session",
                                 publisher=self.events)
        a = dict(item, attempt=number, bag=os.path.join("bags", name), status="recording", notes="", reason="",
                 start=self.rospy.Time.now().to_sec(), end=None,
                 profile=(self.m.data["calibration"] or {}).get("file") if item["experiment"] == 2 else None)
        self.stop_stamp = None
        self.attempt = a
        self.m.data["attempts"].append(a)
        self.m.save()
        meta = {"event": "start", "session": os.path.basename(self.folder), "participant": self.m.data["participant"],
                "side": self.side,
                "experiment": item["experiment"], "controller": item["controller"], "task": item["task"],
                "repetition": item["repetition"], "attempt": number, "profile": a["profile"], "stamp": a["start"]}
        self.publish(meta)
        self.say("RECORDING %s -> %s" % (item["id"], a["bag"]))
        self.monitor.trial_start = time.monotonic()
        with self.recorder.watched(self.m.data["options"]["min_free_mb"]):
            while True:
                key = self.keys.choose("[e] end the trial  [a/space/Esc] STOP  [v] adverse event", "eav")
                if key != "v":
                    break
                self.adverse_key()
            if key == "e":
                self.disarm()  # the end of every trial: still until armed for the next
        self.monitor.trial_start = None
        a["end"] = self.rospy.Time.now().to_sec()
        if self.stop_stamp is not None:
            a["stopped"] = self.stop_stamp
        self.m.save()
        self.ask_pending_actions()
        self.add_note(self.keys.text("notes (no names; - for none):"))  # saved as soon as typed
        self.publish(dict(meta, event="end", stamp=a["end"], notes=a["notes"]))
        time.sleep(END_MARK_DELIVERY)
        closed = self.recorder.stop()
        self.recorder = None
        if not closed:
            a["status"], a["reason"] = "failed", "rosbag record left no bag"
            self.m.save()
            raise RecordingFailed("the recorder left no bag for %s (see %s.log)" % (item["id"], path))
        if key == "a":
            a["status"], a["reason"] = "aborted", self.keys.text("why was it stopped? (the trial comes again)") or \
                "stopped"
            self.say("stopped: the trial comes again")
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

    def abandon(self, status, reason):
        """The session ends here (interrupt, failure): the walker disarmed first, then the trial under way's bag
        closed, the attempt marked, the manifest written if the disk still lets it."""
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

    # -------------------------------------------------------------- rests and ratings
    def offer_rest(self, why, block=None):
        """The rest prompt: a timed rest, then the optional Borg CR10 fatigue rating; every rest is logged."""
        if block:
            self.m.data["block_rests"].append(block)
        key = self.keys.choose("Rest (%s)?  [r] rest now (timed)  [c] carry on" % why, "rc", live=False)
        if key == "r":
            t0, start = time.monotonic(), now_iso()
            self.monitor.trial_start = t0  # the status line's clock shows the rest's time
            self.keys.choose("RESTING: the status line shows the time;  [c] end the rest", "c")
            self.monitor.trial_start = None
            seconds = time.monotonic() - t0
            borg = self.keys.text("fatigue, Borg CR10 0-10 (- to skip):")
            while borg and not re.match(r"^(10|\d)(\.5)?$", borg):
                borg = self.keys.text("a number 0-10 (halves allowed), or - to skip:")
            self.m.data["rests"].append({"time": start, "why": why, "seconds": round(seconds, 1),
                                         "borg": float(borg) if borg else None})
            self.say("session: rest of %.0f s logged" % seconds)
        self.since_rest = 0
        self.m.save()

    def likert(self, ctrl):
        if ctrl in self.m.data["likert"]:
            return
        while True:
            self.say("Comfort with the %s: the participant's rating 1 (very uncomfortable) - 5 (very\n"
                     "comfortable), or 'unable REASON' / 'declined REASON'" % CONTROLLERS[ctrl])
            v = self.keys.text("rating:")
            words = v.split(None, 1)
            if v in ("1", "2", "3", "4", "5"):
                value = int(v)
                break
            if words and words[0].lower() in RATING_REFUSALS and len(words) == 2:
                value = {"status": words[0].lower(), "reason": words[1]}
                break
            self.say("a whole number 1-5, or unable/declined with a reason")
        self.m.data["likert"][ctrl] = value
        self.m.save()

    # -------------------------------------------------------------- between the experiments
    def calibrate(self):
        """Experiment 1 analysed as `calibrate` does. True: calibrated and confirmed (set_controller loads the
        profile); None: refused, and more Experiment-1 trials were added; False: refused, and the session ends
        there; Refused (raised): refused, stopped, resumable."""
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
            self.m.data["refusal"] = str(e)
            self.m.data["refusals"].append({"time": now_iso(), "reason": str(e), "trials": len(bags)})
            self.m.save()
            self.say("session: the calibration is refused: %s" % e)
            key = self.keys.choose("[m] more Experiment-1 trials (one more repetition of each task)\n"
                                   "[n] end the session without Experiment 2   [q] stop here (resume later)", "mnq",
                                   live=False)
            if key == "m":
                new = self.m.add_repetition(1)
                self.say("session: added %s" % ", ".join(i["id"] for i in new))
                return None
            if key == "q":
                raise Refused("the calibration was refused (%s)" % e)
            self.m.data["phase"] = "refused"
            self.m.save()
            self.say("session: ended without Experiment 2")
            return False
        path = os.path.join(self.folder, "profile.yaml")
        write_atomic(path, calibration.profile_yaml(prof, "session %s, Experiment 1 (%d trials)" % (
            self.m.data["participant"], len(bags)), opts["width_rule"]))
        self.say("session: profile written: %s" % path)
        key = self.keys.choose("[y] load the profile into the controller, start Experiment 2\n"
                               "[q] stop here (resume later)", "yq", live=False)
        if key == "q":
            self.m.data["phase"] = "calibrated"
            self.m.save()
            raise Quit("stopped after the calibration")
        self.m.data["calibration"] = {"file": "profile.yaml", "profile": prof, "width_rule": opts["width_rule"],
                                      "torque_source": opts["torque_source"]}
        self.m.data["refusal"] = None
        self.m.data["phase"] = "experiment2"
        self.m.save()
        return True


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
        manifest = Manifest.create(folder, a.participant, side, tasks, reps, options)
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
