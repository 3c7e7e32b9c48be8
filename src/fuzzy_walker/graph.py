"""Starting the ROS graph a tool runs against, and stopping it again: free ports, the processes a tool starts
(each stopped by its own process group, never by name), a master of its own with sim_trial.launch under it,
waiting for a master, and the signals that end a run.

The tools that only attach to a running walker graph (session, preflight) use wait_master alone; the simulated
trials and the simulated participant start their own graph here.
"""
import ctypes
import os
import signal
import socket
import subprocess
import time


def free_port(kind=socket.SOCK_STREAM):
    """A port on 127.0.0.1 that is free now (kind: SOCK_STREAM for TCP, SOCK_DGRAM for UDP)."""
    s = socket.socket(socket.AF_INET, kind)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class Child:
    """A process this tool started, leading a process session of its own, with its output in `logfile`.

    stop() ends that session only (SIGINT, then SIGTERM, then SIGKILL): everything roslaunch or rosbag started
    under it, nothing else on the machine. With die_with_parent the process also gets SIGINT when this tool
    dies, even by SIGKILL or a crash (PR_SET_PDEATHSIG), so it can close what it writes."""

    def __init__(self, argv, logfile, env=None, die_with_parent=False):
        self.log = open(logfile, "w")
        self.p = subprocess.Popen(argv, env=env, stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True,
                                  preexec_fn=_sigint_on_parent_death if die_with_parent else None)

    def _signal(self, sig):
        try:
            os.killpg(self.p.pid, sig)
        except ProcessLookupError:
            pass

    def alive(self):
        return self.p.poll() is None

    def stop(self, grace=20.0):
        """Stop the session (grace [s] for SIGINT, 5 s for SIGTERM, then SIGKILL); its exit status."""
        if self.p.poll() is None:
            self._signal(signal.SIGINT)
            try:
                self.p.wait(grace)
            except subprocess.TimeoutExpired:
                self._signal(signal.SIGTERM)
                try:
                    self.p.wait(5)
                except subprocess.TimeoutExpired:
                    self._signal(signal.SIGKILL)
                    self.p.wait()
        if not self.log.closed:
            self.log.close()
        return self.p.returncode


def _sigint_on_parent_death():
    """In the child, before exec: SIGINT when the process that started it ends (Linux prctl; elsewhere nothing)."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGINT)  # 1: PR_SET_PDEATHSIG
    except OSError:
        pass


def start_sim_graph(logs, speed, rviz=False):
    """A master of its own on a free port and sim_trial.launch under it, with ROS_HOME and the logs in `logs`;
    this process's environment points at that master. Returns the roslaunch Child (stop it to end the graph)."""
    env = dict(os.environ)
    env["ROS_MASTER_URI"] = "http://127.0.0.1:%d" % free_port()
    env["ROS_HOME"] = logs
    env["ROS_LOG_DIR"] = logs
    os.environ.update({k: env[k] for k in ("ROS_MASTER_URI", "ROS_HOME", "ROS_LOG_DIR")})
    return Child(["roslaunch", "fuzzy_walker", "sim_trial.launch",
                  "rviz:=%s" % ("true" if rviz else "false"), "speed:=%g" % speed,
                  "rdt_port:=%d" % free_port(socket.SOCK_DGRAM), "http_port:=%d" % free_port()],
                 os.path.join(logs, "roslaunch.log"), env)


def wait_master(timeout=30.0):
    """True once the master of ROS_MASTER_URI answers, False if it has not within timeout [s] (0: ask once)."""
    import rosgraph
    t0 = time.monotonic()
    while True:
        if rosgraph.is_master_online():
            return True
        if time.monotonic() - t0 >= timeout:
            return False
        time.sleep(0.2)


def interrupt_on_signals():
    """SIGINT and SIGTERM stop the tool the way Ctrl-C does: KeyboardInterrupt, once, so the tool's own cleanup
    (its graph, its recorder, its manifest) runs and a second signal cannot break that cleanup off. A process
    started in the background by a script inherits SIGINT ignored, and Python then leaves it ignored; SIGTERM
    would end it with what it started orphaned."""
    stopping = []

    def stop(signum, _frame):
        if not stopping:
            stopping.append(signum)
            raise KeyboardInterrupt("signal %d" % signum)
    signal.signal(signal.SIGINT, stop)
    signal.signal(signal.SIGTERM, stop)
