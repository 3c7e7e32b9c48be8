"""A dead or frozen manager: what stops the walker is then the base's own command timeout. The walker graph
(test/integration/dead_manager.launch: synthetic inputs, ranger_base on the unix wire) walks the simulated Ranger,
which runs in a process of its own with its firmware-like 500 ms timeout (sim_ranger_base.cpp); the manager is
SIGKILLed mid-walk, and in a second run SIGSTOPped, and the base's true pose (sim/base_pose at 200 Hz) says how far
it went on. After a SIGCONT the frozen graph must not drive again: the stall disarms it.

Everything here is this test's own: its master, the simulated base, the pose recorder and the graph, stopped by PID.
"""
import math
import os
import signal
import shutil
import subprocess
import sys
import time
import uuid
import xmlrpc.client

import pytest
from fuzzy_walker.graph import free_port

SIM_TIMEOUT = 0.5   # [s] the simulated base's own command timeout
SIM_DECEL = 4.0     # [m/s^2] its braking
WALKING = 0.35      # [m/s] the speed that counts as walking before the fault
MARGIN = 0.05       # [m] the pose's 200 Hz steps, and this shared machine's scheduling of the base's timer
STILL = 0.005       # [m] travel that counts as none
SETTLED = 1.0       # [s] no motion for this long is standing


class Rig:
    """The master, the simulated base, a pose recorder and (re)launches of the graph, all started here."""

    def __init__(self, tmp):
        self.tmp, self.procs = tmp, []
        port = free_port()
        self.wire = "dead_manager_" + uuid.uuid4().hex[:8]
        self.env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_HOME=str(tmp / "ros"),
                        ROS_LOG_DIR=str(tmp / "ros" / "log"))
        self.start(["roscore", "-p", str(port)], "roscore")
        self.wait(lambda: subprocess.run(["rostopic", "list"], env=self.env, capture_output=True).returncode == 0,
                  30.0, "the master")
        self.start(["rosrun", "nodelet", "nodelet", "standalone", "fuzzy_walker/SimRangerBase", "__name:=sim_base",
                    "_interface:=unix", "_unix_wire:=" + self.wire, "_pose_rate:=200"], "sim_base")
        self.poses_file = tmp / "poses.csv"
        self.start(["rostopic", "echo", "-p", "/sim/base_pose"], "poses", stdout=open(self.poses_file, "w"))
        self.graph = None

    def start(self, argv, name, stdout=None):
        log = stdout or open(self.tmp / (name + ".log"), "w")
        p = subprocess.Popen(argv, env=self.env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        self.procs.append(p)
        return p

    @staticmethod
    def wait(cond, seconds, what):
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            if cond():
                return
            time.sleep(0.2)
        raise AssertionError("%s did not come up within %.0f s" % (what, seconds))

    def launch(self):
        self.graph = self.start(["roslaunch", "fuzzy_walker", "dead_manager.launch", "wire:=" + self.wire], "graph")
        r = subprocess.run([sys.executable, "-m", "fuzzy_walker.arm", "--tare", "--wait", "60"], env=self.env,
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, "the walker would not arm: " + r.stdout + r.stderr

    def manager_pid(self):
        master = xmlrpc.client.ServerProxy(self.env["ROS_MASTER_URI"])
        code, _, uri = master.lookupNode("/test_dead_manager", "/walker_manager")
        assert code == 1, "no /walker_manager on the master"
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/test_dead_manager")
        return pid

    def poses(self):
        """(receipt [s, wall], x, y) of every pose recorded so far."""
        out = []
        with open(self.poses_file) as f:
            for line in f:
                parts = line.strip().split(",")
                if len(parts) >= 3 and parts[0].isdigit():
                    out.append((int(parts[0]) * 1e-9, float(parts[1]), float(parts[2])))
        return out

    def speed(self):
        p = [q for q in self.poses() if q[0] >= time.time() - 0.5]
        if len(p) < 2 or p[-1][0] - p[0][0] < 0.3:
            return 0.0
        return math.hypot(p[-1][1] - p[0][1], p[-1][2] - p[0][2]) / (p[-1][0] - p[0][0])

    def walk(self):
        self.wait(lambda: self.speed() > WALKING, 30.0, "walking")
        time.sleep(1.0)
        return self.speed()

    def until_still(self, t0, seconds=5.0):
        """(travel since t0 [m], when it stopped [s after t0]) once the base stood SETTLED."""
        deadline = time.time() + seconds
        while time.time() < deadline:
            time.sleep(0.1)
            p = [q for q in self.poses() if q[0] >= t0]
            if len(p) < 2 or p[-1][0] - t0 < SETTLED:
                continue
            last = p[-1]
            moving = [q for q in p if math.hypot(q[1] - last[1], q[2] - last[2]) > STILL / 2]
            stopped_at = moving[-1][0] if moving else t0
            if last[0] - stopped_at >= SETTLED:
                return math.hypot(last[1] - p[0][1], last[2] - p[0][2]), stopped_at - t0
        raise AssertionError("the base did not stop within %.0f s" % seconds)

    def stop_graph(self):
        if self.graph is not None and self.graph.poll() is None:
            os.killpg(self.graph.pid, signal.SIGINT)
            try:
                self.graph.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(self.graph.pid, signal.SIGKILL)
                self.graph.wait()

    def close(self):
        self.stop_graph()
        for p in reversed(self.procs):
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGINT)
                    p.wait(20)
                except (ProcessLookupError, subprocess.TimeoutExpired):
                    try:
                        os.killpg(p.pid, signal.SIGKILL)
                    except ProcessLookupError:
                        pass
                    p.wait()


@pytest.fixture
def rig(tmp_path):
    if shutil.which("roslaunch") is None or not os.environ.get("ROS_PACKAGE_PATH"):
        pytest.skip("needs the built workspace sourced (scripts/run_tests.sh does this)")
    r = Rig(tmp_path)
    yield r
    r.close()


def allowed(v):
    """Travel [m] at v [m/s] until the base's own timeout and its braking stop it."""
    return v * SIM_TIMEOUT + v * v / (2 * SIM_DECEL) + MARGIN


def test_a_killed_or_frozen_manager_is_stopped_by_the_base_timeout(rig):
    rig.launch()
    v = rig.walk()
    pid = rig.manager_pid()
    t_kill = time.time()
    os.kill(pid, signal.SIGKILL)  # the manager this test's launch started
    travel, took = rig.until_still(t_kill)
    print("SIGKILL at %.2f m/s: the simulated base went on %.3f m and stood %.2f s after (its own %.1f s timeout); "
          "allowed %.3f m" % (v, travel, took, SIM_TIMEOUT, allowed(v)))
    assert travel <= allowed(v)
    assert took <= SIM_TIMEOUT + v / SIM_DECEL + 0.3
    # required="true": the launch went down with its manager, instead of a graph that looks alive
    rig.graph.wait(30)

    rig.launch()
    v = rig.walk()
    pid = rig.manager_pid()
    t_stop = time.time()
    os.kill(pid, signal.SIGSTOP)
    try:
        travel, took = rig.until_still(t_stop)
    finally:
        os.kill(pid, signal.SIGCONT)
    t_cont = time.time()
    print("SIGSTOP at %.2f m/s: the simulated base went on %.3f m and stood %.2f s after; allowed %.3f m" % (
        v, travel, took, allowed(v)))
    assert travel <= allowed(v)
    # the frozen graph resumes: its stall disarmed it, so it does not drive again with the hand still pushing
    time.sleep(3.0)
    after = [q for q in rig.poses() if q[0] >= t_cont]
    moved = math.hypot(after[-1][1] - after[0][1], after[-1][2] - after[0][2]) if len(after) > 1 else 0.0
    print("after SIGCONT: the base moved %.4f m in 3 s" % moved)
    assert moved < STILL
    state = subprocess.run(["rostopic", "echo", "-n", "1", "/safety/state"], env=rig.env, capture_output=True,
                           text=True, timeout=30).stdout
    assert "armed: False" in state, state
    assert "stall" in state, state
