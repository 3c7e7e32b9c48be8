"""The protocol's steps with one participant on the running graph (Session), kept in the session's manifest:
the trials and their stop keys, the readiness checklist, rests, ratings, adverse events, notes and the
calibration. The command line around it, and what the graph was started with, are fuzzy_walker.session."""
import os
import re
import textwrap
import threading
import time

from fuzzy_walker import analysis, calibration, report, tables, topics, walker_client
from fuzzy_walker.controllers import CONVENTIONAL, fuzzy_params
from fuzzy_walker.keys import Quit
from fuzzy_walker.manifest import CONTROLLERS, block_of
from fuzzy_walker.recording import Recorder
from fuzzy_walker.session_events import SessionEvents, now_iso
from fuzzy_walker.runfolder import RecordingFailed, free_mb, write_atomic

TASK_NAMES = {"S": "straight 5 m", "SL": "straight 4 m then left turn", "SR": "straight 4 m then right turn"}
PARTICIPANT = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_-]{0,31}$")
EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_REFUSED, EXIT_RECORDING, EXIT_GRAPH, EXIT_NOT_READY, EXIT_INTERRUPTED = \
    0, 1, 2, 3, 4, 5, 6, 130
DEFAULT_MIN_FREE_MB = 2000  # [MB] no trial starts, and a running one stops, below this much free disk
DEFAULT_REST_EVERY = 5  # a rest is offered after this many trials of a block (0: only between the blocks)
END_MARK_DELIVERY = 0.3  # [s, wall] for the end mark to reach the recorder before it stops
PREFLIGHT_TRIES = 15  # a scripted experimenter asks preflight again this often, PREFLIGHT_PAUSE [s] apart: the
# simulated participant lets go REACTION (2 s simulated) after a stop, up to ~10 s of wall time on a busy host
PREFLIGHT_PAUSE = 2.0
# the readiness checklist before the sitting's first trial: every answer must be yes
CHECKLIST = (("consent", "the participant's consent is recorded"), ("spotter", "a spotter is present"),
             ("gait_belt", "the gait belt is on"),
             ("estop_tried", "the hardware e-stop was tried (pressed, stopped, released)"))
# the supervisor's limits shown with the checklist (safety_supervisor's parameters, those present)
LIMITS = ("max_linear", "max_angular_dps", "max_push", "max_load", "deadman_force", "fault_linear_decel")
RATING_REFUSALS = ("unable", "declined")  # a Likert answer may be one of these, with a reason


class Refused(Quit):
    """The calibration was refused and the experimenter stopped there: resumable, exit 3."""


class NotReady(Quit):
    """The readiness checklist was not passed: nothing was armed, exit 6."""


class Session(SessionEvents):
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
    def set_controller(self, controller):
        """CC: the paper's conventional controller; PC: the fuzzy law with the session's profile."""
        if controller == "CC":
            params, law = CONVENTIONAL, "admittance"
        else:
            params, law = fuzzy_params(self.m.data["calibration"]["profile"]), "fuzzy"
        walker_client.use_controller(params, law, self.monitor)
        self.say("session: controller in force: %s" % law)

    # -------------------------------------------------------------- trials
    def after_blocks(self, upcoming):
        """What follows every block before the block named `upcoming` (None: the end of the session), once each,
        also after a resume: its comfort rating (a compared block with a kept trial), then the rest between the
        blocks (unless the session ends there)."""
        names = self.m.blocks()
        for name in names[:names.index(upcoming)] if upcoming else names:
            if name in CONTROLLERS and self.m.kept(block=name):
                self.likert(name)
            if upcoming and name not in self.m.data.setdefault("block_rests", []):
                self.offer_rest("between the blocks", block=name)

    def run(self):
        self.check_graph()
        self.disarm()  # the sitting starts disarmed, whatever the graph was left in
        self.readiness()
        current = None
        while True:
            item = self.m.next_item()
            self.after_blocks(block_of(item) if item else None)
            if item is not None and item["experiment"] == 2 and self.m.data["calibration"] is None:
                got = self.calibrate()
                if got is False:
                    return EXIT_REFUSED
                if got is None:  # more Experiment-1 trials
                    continue
            if item is None:
                break
            if block_of(item) != current:
                self.set_controller(item["controller"])
                current = block_of(item)
                self.since_rest = 0
            self.trial(item)
        self.m.data["phase"] = "done"
        self.m.save()
        text = report.write_session_report(self.folder)
        self.say(text)
        self.say("session: done; report %s" % os.path.join(self.folder, "report.md"))
        return EXIT_OK

    def trial(self, item):
        attempts = self.m.attempts_of(item["id"])
        name = block_of(item)
        block = [i["id"] for i in self.m.data["plan"] if block_of(i) == name]
        every = self.m.data["options"].get("rest_every", 0)
        if every and self.since_rest >= every:
            self.offer_rest("after %d trials" % self.since_rest)
        where = "Experiment %d" % item["experiment"] if self.m.data["order"] == "paper" else \
            "Experiment %d, %s block" % (item["experiment"], name)
        self.say("\nNext: %s (%s), repetition %d of %d, %s\n  [%s, trial %d of %d%s]" % (
            item["task"], TASK_NAMES[item["task"]], item["repetition"], self.m.data["repetitions"],
            CONTROLLERS[item["controller"]], where, block.index(item["id"]) + 1, len(block),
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
                why = self.keys.text("why end %s here?" % where) or "ended early"
                n = self.m.skip_rest_of(name, "block ended early: " + why)
                self.say("session: %s ended early; %d trial(s) skipped (%s)" % (where, n, why))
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
                 profile=(self.m.data["calibration"] or {}).get("file") if item["controller"] == "PC" else None)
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
