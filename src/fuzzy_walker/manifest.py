"""A session's manifest (manifest.json in its folder): the plan of the protocol, every attempt of a trial and its
status, the comfort ratings, the calibration and the phase. It is the session's whole state: written
atomically after every change of an attempt's status, and all a resumed session or a report needs.

An attempt's status: recording (under way), done (kept), redo and aborted (set aside: the trial comes again),
discarded (dropped, with its reason), interrupted (the session stopped during it: it comes again), failed (the
recording failed), skipped (not run: its block ended early or the plan was trimmed; no bag). A plan item with
an attempt done, discarded or skipped is settled. Beside them: the readiness checklists, the adverse events,
the rests and the refusals of the calibration, each kept as it happens.
"""
import datetime
import json
import os
import threading

from fuzzy_walker.runfolder import write_atomic

VERSION = 1
FINAL = ("done", "discarded", "skipped")  # the statuses that settle a plan item
# the controller of each of the paper's experiments: Experiment 1 CC, Experiment 2 PC (the calibrated profile)
CONTROLLERS = {"CC": "conventional controller", "PC": "fuzzy controller"}
EXPERIMENTS = ((1, "CC"), (2, "PC"))


def plan(tasks, reps):
    """Every trial of the protocol in order: Experiment 1 (CC) then Experiment 2 (PC), each task x repetition."""
    return [{"id": "e%d-%s-%d" % (exp, task, rep), "experiment": exp, "controller": ctrl, "task": task,
             "repetition": rep}
            for exp, ctrl in EXPERIMENTS for task in tasks for rep in range(1, reps + 1)]


class Manifest:
    """The session's state in `folder`; `data` is manifest.json's content, save() writes it."""

    def __init__(self, folder, data):
        self.folder, self.data = folder, data
        self.lock = threading.RLock()  # the ROS service's thread records events and notes too

    @staticmethod
    def _lists(data):
        for key in ("checklists", "events", "rests", "refusals"):
            data.setdefault(key, [])
        return data

    @classmethod
    def create(cls, folder, participant, side, tasks, reps, options):
        data = {"version": VERSION, "participant": participant, "side": side, "tasks": tasks, "repetitions": reps,
                "created": datetime.datetime.now().isoformat(timespec="seconds"), "options": options,
                "plan": plan(tasks, reps), "attempts": [], "likert": {}, "calibration": None, "phase": "experiment1"}
        m = cls(folder, cls._lists(data))
        m.save()
        return m

    @classmethod
    def load(cls, folder):
        path = os.path.join(folder, "manifest.json")
        with open(path) as f:
            data = json.load(f)
        if data.get("version") != VERSION:
            raise ValueError("%s is not a session manifest of this version" % path)
        return cls(folder, cls._lists(data))

    def save(self):
        """Write manifest.json atomically (RecordingFailed when the disk refuses; the previous version stays)."""
        with self.lock:
            write_atomic(os.path.join(self.folder, "manifest.json"), json.dumps(self.data, indent=1, sort_keys=True))

    def skip(self, item, reason):
        """`item` settled without a run (its block ended early, the plan trimmed), with the reason."""
        self.data["attempts"].append(dict(item, attempt=len(self.attempts_of(item["id"])) + 1, bag=None,
                                          status="skipped", notes="", reason=reason, start=None, end=None))

    def skip_rest_of(self, experiment, reason):
        """Every unsettled trial of `experiment` skipped; saved. Returns how many."""
        left = [i for i in self.data["plan"] if i["experiment"] == experiment and not self.settled(i)]
        for i in left:
            self.skip(i, reason)
        self.save()
        return len(left)

    def trim(self, tasks, reps, reason):
        """The unsettled trials outside `tasks` or beyond `reps` repetitions (the trials added after a refused
        calibration excepted: they are extra by design) skipped (--resume trimming); saved."""
        left = [i for i in self.data["plan"] if not self.settled(i) and (
            i["task"] not in tasks or (i["repetition"] > reps and not i.get("added")))]
        for i in left:
            self.skip(i, reason)
        self.save()
        return len(left)

    def add_repetition(self, experiment):
        """One more repetition of every task in `experiment`, after its other trials (more Experiment-1 trials
        after a refused calibration); saved. Returns the new items."""
        mine = [i for i in self.data["plan"] if i["experiment"] == experiment]
        ctrl = mine[0]["controller"]
        new = []
        for task in self.data["tasks"]:
            rep = max([i["repetition"] for i in mine if i["task"] == task] or [0]) + 1
            new.append({"id": "e%d-%s-%d" % (experiment, task, rep), "experiment": experiment, "controller": ctrl,
                        "task": task, "repetition": rep, "added": True})
        at = self.data["plan"].index(mine[-1]) + 1
        self.data["plan"][at:at] = new
        self.save()
        return new

    def attempts_of(self, item_id):
        return [a for a in self.data["attempts"] if a["id"] == item_id]

    def settled(self, item):
        return any(a["status"] in FINAL for a in self.attempts_of(item["id"]))

    def next_item(self):
        return next((i for i in self.data["plan"] if not self.settled(i)), None)

    def kept(self, experiment=None):
        """The attempts the analysis and the report use: the kept ones, in plan order."""
        out = []
        for item in self.data["plan"]:
            if experiment is not None and item["experiment"] != experiment:
                continue
            out += [a for a in self.attempts_of(item["id"]) if a["status"] == "done"]
        return out

    def mark_interrupted(self):
        """Attempts a crashed or killed session left recording: marked, set aside, to be run again."""
        n = 0
        for a in self.data["attempts"]:
            if a["status"] == "recording":
                a["status"] = "interrupted"
                a["reason"] = "the session stopped during this trial"
                n += 1
        if n:
            self.save()
        return n
