"""base_timeout_check measures the base's own command timeout and writes it into the walker file: here against the
simulated Ranger (SimRangerBase, in a process of its own on the unix wire), whose firmware-like timeout is 500 ms and
whose braking is 4 m/s^2 (sim_ranger_base.cpp), through the same probe and driver the real base gets. It refuses
without --wheels-lifted, and while a base driver is on the master."""
import os
import shutil
import signal
import subprocess
import sys
import time
import uuid

import pytest
import yaml
from fuzzy_walker.graph import free_port

SIM_TIMEOUT = 0.5  # [s] SimRangerBase's own command timeout
SIM_DECEL = 4.0    # [m/s^2] its braking (~max_decel)
FEEDBACK = 0.02    # [s] its 0x221 period: a measurement lands within one period (plus a loaded host's delay)
SLACK = 0.1        # [s] for this shared machine's scheduling of the two processes


@pytest.fixture
def graph(tmp_path):
    if shutil.which("roslaunch") is None or not os.environ.get("ROS_PACKAGE_PATH"):
        pytest.skip("needs the built workspace sourced (scripts/run_tests.sh does this)")
    wire = "timeout_check_" + uuid.uuid4().hex[:8]
    extra = []

    def start(fake_driver=False):
        launch = tmp_path / "graph.launch"
        nodes = ['<node pkg="nodelet" type="nodelet" name="sim_base" args="standalone fuzzy_walker/SimRangerBase">'
                 '<param name="interface" value="unix"/><param name="unix_wire" value="%s"/></node>' % wire]
        if fake_driver:  # something that says it drives a base, as ranger_base does
            nodes.append('<node pkg="rostopic" type="rostopic" name="some_base" '
                         'args="pub -l base/interface std_msgs/String \'data: socketcan:can0\'"/>')
        launch.write_text("<launch>%s</launch>" % "".join(nodes))
        port = free_port()
        env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_HOME=str(tmp_path / "ros"),
                   ROS_LOG_DIR=str(tmp_path / "ros" / "log"))
        p = subprocess.Popen(["roslaunch", "-p", str(port), str(launch)], env=env, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, start_new_session=True)
        extra.append(p)
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline:
            r = subprocess.run(["rostopic", "list"], env=env, capture_output=True, text=True)
            # the fake driver counts once it publishes: the simulated base subscribes to base/interface itself,
            # so the topic is listed before the driver has registered
            if r.returncode == 0 and "/sim/base_pose" in r.stdout and (not fake_driver or driver_publishes(env)):
                return env, wire
            time.sleep(0.3)
        raise AssertionError("the simulated base did not come up")
    yield start
    for p in extra:  # only what this test started, by its process group
        try:
            os.killpg(p.pid, signal.SIGINT)
            p.wait(20)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def driver_publishes(env):
    r = subprocess.run(["rostopic", "info", "/base/interface"], env=env, capture_output=True, text=True)
    publishers = r.stdout.split("Publishers:")[-1].split("Subscribers:")[0]
    return r.returncode == 0 and "/some_base" in publishers


def walker_file(tmp_path):
    src = os.path.join(os.path.dirname(__file__), "..", "..", "config", "walker", "default.yaml")
    dst = tmp_path / "walker.yaml"
    shutil.copy(src, dst)
    return str(dst)


def check(env, walker, *extra):
    return subprocess.run([sys.executable, "-m", "fuzzy_walker.base_timeout_check", "--walker", walker] + list(extra),
                          env=env, capture_output=True, text=True, timeout=90)


def test_measures_the_simulated_base_and_writes_the_walker_file(graph, tmp_path):
    env, wire = graph()
    walker = walker_file(tmp_path)
    before = yaml.safe_load(open(walker))
    r = check(env, walker, "--wheels-lifted", "--interface", "unix", "--wire", wire)
    print(r.stdout, r.stderr)
    assert r.returncode == 0, r.stdout + r.stderr
    after = yaml.safe_load(open(walker))
    base = after["base"]
    # the timeout is the simulated firmware's, seen through its 50 Hz feedback
    assert SIM_TIMEOUT <= base["command_timeout"] <= SIM_TIMEOUT + FEEDBACK + SLACK, base
    # and it stands still a braking time later: 0.2 m/s at 4 m/s^2 is 50 ms
    braking = 0.2 / SIM_DECEL
    assert base["time_to_stop"] >= base["command_timeout"] + braking - FEEDBACK, base
    assert base["time_to_stop"] <= SIM_TIMEOUT + braking + 2 * FEEDBACK + SLACK, base
    assert base["measured"]
    # everything else of the file stays, comments too
    assert {k: v for k, v in after.items() if k != "base"} == before
    assert open(walker).read().startswith("# One walker's geometry")
    # measured again: one base block, the new one
    r = check(env, walker, "--wheels-lifted", "--interface", "unix", "--wire", wire)
    assert r.returncode == 0, r.stdout + r.stderr
    assert open(walker).read().count("\nbase:") == 1


def test_refuses_without_the_wheels_lifted(tmp_path):
    walker = walker_file(tmp_path)
    text = open(walker).read()
    r = check(dict(os.environ), walker)
    assert r.returncode == 2
    assert "REFUSED" in r.stdout and "Lift the wheels" in r.stdout
    assert open(walker).read() == text


def test_refuses_while_a_base_driver_is_on_the_master(graph, tmp_path):
    env, wire = graph(fake_driver=True)
    walker = walker_file(tmp_path)
    text = open(walker).read()
    r = check(env, walker, "--wheels-lifted", "--interface", "unix", "--wire", wire)
    assert r.returncode == 2, r.stdout + r.stderr
    assert "/some_base drives the base" in r.stdout
    assert open(walker).read() == text
