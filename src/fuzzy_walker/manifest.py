"""A session's manifest (manifest.json in its folder): the plan of the protocol, every attempt of a trial and its
status, the comfort ratings, the calibration and the phase. It is the session's whole state: written
atomically after every change of an attempt's status, and all a resumed session or a report needs.

An attempt's status: recording (under way), done (kept), redo and aborted (set aside: the trial comes again),
discarded (dropped, with its reason), interrupted (the session stopped during it: it comes again), failed (the
recording failed), skipped (not run: its block ended early or the plan was trimmed; no bag). A plan item with
an attempt done, discarded or skipped is settled. Beside them: the readiness checklists, the adverse events,
the rests and the refusals of the calibration, each kept as it happens.

The order of the blocks (`order`): `paper`, Experiment 1 (CC, which also calibrates the profile) then
Experiment 2 (PC); or a counterbalanced one, `cc-pc` / `pc-cc`: Experiment 1 (CC) only calibrates, and
Experiment 2 compares a CC block and a PC block in that order. A lab alternates the two across participants.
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
ORDERS = ("paper", "cc-pc", "pc-cc")
CALIBRATION = "calibration"  # the name of Experiment 1's block in a counterbalanced order (not compared)


def blocks_of(order):
    """(experiment, controller, block name, id prefix) of each block of `order`, in the order they run."""
    if order == "paper":
        return [(1, "CC", "CC", "e1"), (2, "PC", "PC", "e2")]
    if order not in ORDERS:
        raise ValueError("order is one of %s, not %r" % (", ".join(ORDERS), order))
    first, second = order.upper().split("-")
    return [(1, "CC", CALIBRATION, "e1")] + [(2, c, c, "e2-" + c) for c in (first, second)]


def block_of(item):
    """The block an item belongs to (manifests without the key: the paper's order)."""
    return item.get("block") or ("CC" if item["experiment"] == 1 else "PC")


def plan(tasks, reps, order="paper"):
    """Every trial of the protocol in order: each block of `order` (blocks_of), each task x repetition."""
    return [{"id": "%s-%s-%d" % (prefix, task, rep), "experiment": exp, "controller": ctrl, "block": name,
             "task": task, "repetition": rep}
            for exp, ctrl, name, prefix in blocks_of(order) for task in tasks for rep in range(1, reps + 1)]


class Manifest:
    """The session's state in `folder`; `data` is manifest.json's content, save() writes it."""

    def __init__(self, folder, data):
        self.folder, self.data = folder, data
        self.lock = threading.RLock()  # the ROS service's thread records events and notes too

    @staticmethod
    def _lists(data):
        for key in ("checklists", "events", "rests", "refusals"):
            data.setdefault(key, [])
        data.setdefault("order", "paper")
        return data

    @classmethod
    def create(cls, folder, participant, side, tasks, reps, options, order="paper"):
        data = {"version": VERSION, "participant": participant, "side": side, "tasks": tasks, "repetitions": reps,
                "created": datetime.datetime.now().isoformat(timespec="seconds"), "options": options,
                "order": order, "plan": plan(tasks, reps, order), "attempts": [], "likert": {}, "calibration": None,
                "phase": "experiment1"}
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

    def blocks(self):
        """The plan's block names in the order they run."""
        out = []
        for i in self.data["plan"]:
            if block_of(i) not in out:
                out.append(block_of(i))
        return out

    def compared(self, attempt):
        """Whether a kept attempt is one of the controllers' comparison (a calibration-only block's is not)."""
        return block_of(attempt) != CALIBRATION

    def skip_rest_of(self, block, reason):
        """Every unsettled trial of the block named `block` skipped; saved. Returns how many."""
        left = [i for i in self.data["plan"] if block_of(i) == block and not self.settled(i)]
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
                        "block": block_of(mine[0]), "task": task, "repetition": rep, "added": True})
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

    def kept(self, experiment=None, block=None):
        """The attempts the analysis and the report use: the kept ones, in plan order (of `experiment`, of the
        block named `block`, when given)."""
        out = []
        for item in self.data["plan"]:
            if experiment is not None and item["experiment"] != experiment:
                continue
            if block is not None and block_of(item) != block:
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
