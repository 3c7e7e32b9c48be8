"""scripts/realtime_exec, the manager's launch-prefix for realtime_priority:=N: SCHED_FIFO where the user may,
normal priority with a warning where not, refusal of a bad priority. The unprivileged case runs as nobody
(setpriv) when the tests run as root, so both branches are exercised on a machine that permits SCHED_FIFO."""
import os
import subprocess

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
EXEC = os.path.join(ROOT, "scripts", "realtime_exec")
SHOW = ["sh", "-c", "chrt -p $$"]  # the policy of the command realtime_exec ran


def run(args, as_nobody=False):
    cmd = [EXEC] + args
    if as_nobody:
        cmd = ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"] + cmd
    return subprocess.run(cmd, capture_output=True, text=True, timeout=30)


def permitted():
    return subprocess.call(["chrt", "--fifo", "1", "true"], stderr=subprocess.DEVNULL) == 0


def test_fifo_where_permitted_normal_with_a_warning_where_not():
    p = run(["20"] + SHOW)
    assert p.returncode == 0, p.stderr
    if permitted():
        assert "SCHED_FIFO" in p.stdout and "priority: 20" in p.stdout
        assert p.stderr == ""
    else:
        assert "SCHED_OTHER" in p.stdout
        assert "not permitted" in p.stderr


def test_an_unprivileged_user_gets_normal_priority_and_a_warning():
    if os.geteuid() != 0:
        if permitted():
            pytest.fail("cannot test the unprivileged case: not root, but SCHED_FIFO is permitted (rtprio limit)")
        p = run(["20"] + SHOW)
    else:
        p = run(["20"] + SHOW, as_nobody=True)
    assert p.returncode == 0, p.stderr
    assert "SCHED_OTHER" in p.stdout
    assert "not permitted" in p.stderr


def test_zero_is_normal_scheduling_and_bad_priorities_are_refused():
    p = run(["0"] + SHOW)
    assert p.returncode == 0 and "SCHED_OTHER" in p.stdout and p.stderr == ""
    for bad in ("x", "", "100", "-3"):
        p = run([bad, "true"])
        assert p.returncode == 2, bad
        assert "PRIORITY" in p.stderr
