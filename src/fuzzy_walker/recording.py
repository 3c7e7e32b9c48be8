"""One rosbag recorder, as the simulated trials and the participant sessions both use it.

A Recorder is `rosbag record` of one bag, started by this tool in a process session of its own:
- it counts as started once the master lists it on every topic it records (and, given the tool's mark
  publisher, once that publisher is connected to it), so nothing the tool publishes afterwards is lost;
- it gets SIGINT when the tool dies, even by SIGKILL or a crash, and then closes its bag (rosbag renames
  NAME.bag.active to NAME.bag once the bag is whole);
- stop() closes it and syncs the bag and its folder to disk before the bag counts;
- watched() raises RecordingFailed in the tool's main thread when the recorder exits by itself or the disk
  drops below a floor, while the tool waits for something else (the experimenter's key).
"""
import contextlib
import os
import re
import signal
import threading
import time

from fuzzy_walker.graph import Child
from fuzzy_walker.runfolder import RecordingFailed, free_mb, fsync_dir

# rosbag record (ROS 1) closes its bag and exits when less than 1 GiB (1073.7 MB) is free (recorder.cpp
# checkDisk): a tool's own floor must lie above that, so the tool stops a recording and says why first
ROSBAG_FLOOR_MB = 1100
START_TIMEOUT = 20.0  # [s, wall] for the master to list the recorder on every topic
CLOSE_TIMEOUT = 15.0  # [s, wall] for NAME.bag.active to become NAME.bag once the recorder has stopped


class Recorder:
    def __init__(self, path, topics, tool, wait=None, publisher=None):
        """Starts rosbag record of `topics` into `path` as node /<tool>_recorder_<bag name> and returns once it is
        started (see the module's docstring). wait() runs between the checks (the simulated trials advance
        their clock there); without it the check sleeps 50 ms. RecordingFailed when it does not start."""
        import rosgraph
        self.path = path
        # a name of its own per bag, so the subscription and the connection waited for are this recorder's,
        # not those of the one before it (whose socket a publisher may not have dropped yet)
        stem = re.sub(r"[^A-Za-z0-9_]", "_", os.path.basename(path).rsplit(".bag", 1)[0])
        self.name = "/%s_recorder_%s" % (tool, stem)
        self.child = Child(["rosbag", "record", "-O", path, "__name:=" + self.name[1:]] + list(topics),
                           path + ".log", die_with_parent=True)
        master = rosgraph.Master(self.name)
        t0 = time.monotonic()
        while time.monotonic() - t0 < START_TIMEOUT:
            subs = dict(master.getSystemState()[1])
            if all(self.name in subs.get(t, []) for t in topics) and (publisher is None or self.connected(publisher)):
                return
            if not self.child.alive():
                break
            if wait is None:
                time.sleep(0.05)
            else:
                wait()
        self.stop()
        raise RecordingFailed("rosbag record did not start on %s (see %s.log)" % (", ".join(topics), path))

    def connected(self, publisher):
        """Whether the rospy `publisher` has a live connection to this recorder (the caller id its subscriber
        sent in the TCPROS handshake)."""
        impl = getattr(publisher, "impl", None)
        conns = list(getattr(impl, "connections", None) or [])
        return any(getattr(c, "endpoint_id", None) == self.name and not getattr(c, "done", False) for c in conns)

    def alive(self):
        return self.child.alive()

    def stop(self):
        """Stop the recorder and wait for its bag; True when the bag is closed and synced to disk."""
        self.child.stop()
        t0 = time.monotonic()  # a recorder that got to write renames NAME.bag.active once the bag is whole
        while os.path.exists(self.path + ".active") and time.monotonic() - t0 < CLOSE_TIMEOUT:
            time.sleep(0.1)
        if not os.path.isfile(self.path) or os.path.exists(self.path + ".active"):
            return False
        with open(self.path, "rb") as f:
            os.fsync(f.fileno())
        fsync_dir(os.path.dirname(os.path.abspath(self.path)))
        return True

    @contextlib.contextmanager
    def watched(self, min_free_mb, period=0.25):
        """The body runs with this recorder and the free space of its folder checked every `period` [s]: when the
        recorder exits or less than min_free_mb [MB] is left, RecordingFailed is raised in the main thread
        (through SIGUSR1), wherever the body is waiting. Call from the main thread."""
        folder = os.path.dirname(os.path.abspath(self.path))
        stop = threading.Event()
        problem = []

        def check():
            while not stop.wait(period):
                if not self.alive():
                    problem.append("rosbag record exited during the trial (%.0f MB free; it stops below 1 GiB; "
                                   "see %s.log)" % (free_mb(folder), self.path))
                elif free_mb(folder) < min_free_mb:
                    problem.append("%.1f MB left on the disk, below --min-free-mb %d" % (free_mb(folder), min_free_mb))
                if problem:
                    os.kill(os.getpid(), signal.SIGUSR1)
                    return

        def raise_problem(*_):
            raise RecordingFailed(problem[0])
        signal.signal(signal.SIGUSR1, raise_problem)
        watcher = threading.Thread(target=check, daemon=True)
        watcher.start()
        try:
            yield
        finally:
            stop.set()
            watcher.join()
            signal.signal(signal.SIGUSR1, signal.SIG_DFL)
