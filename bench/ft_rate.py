#!/usr/bin/env python3
"""F/T driver throughput: the simulated Axia80 streams real-time RDT at each rate for 5 s on loopback, and the
driver's own counters say how many records arrived and how many were lost (no Python subscriber in the path).
Usage: bench/ft_rate.py [rate ...]   (default 1000 4000 7000 7812)"""
import os
import random
import subprocess
import sys
import tempfile
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray

LAUNCH = """<launch>
  <node pkg="fuzzy_walker" type="sim_ft_sensor" name="sim_ft_sensor"><param name="rate" value="{rate}"/>
    <param name="http_port" value="{http}"/><param name="port" value="{port}"/>
    <rosparam param="wrench">[10.0, -5.0, 20.0, 1.0, -0.5, 2.0]</rosparam></node>
  <node pkg="nodelet" type="nodelet" name="ft_manager" args="manager"/>
  <node pkg="nodelet" type="nodelet" name="ft_driver" args="load fuzzy_walker/FtDriver ft_manager">
    <param name="address" value="127.0.0.1"/><param name="port" value="{port}"/>
    <param name="calibration_url" value="http://127.0.0.1:{http}/netftcalapi.xml"/></node>
</launch>"""


def counters(timeout=5.0):
    msg = rospy.wait_for_message("/diagnostics", DiagnosticArray, timeout)
    for s in msg.status:
        if s.name.endswith("ft_sensor"):
            return {v.key: v.value for v in s.values}
    return counters(timeout)


def measure_here(rate, port):
    """Runs in a child process whose ROS_MASTER_URI points at this rate's own master."""
    with tempfile.NamedTemporaryFile("w", suffix=".launch", delete=False) as f:
        f.write(LAUNCH.format(rate=rate, http=port + 1, port=port + 2))
    proc = subprocess.Popen(["roslaunch", "--port", str(port), f.name], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        time.sleep(4.0)
        rospy.init_node("ft_rate_bench", anonymous=True, disable_signals=True)
        time.sleep(2.0)
        a = counters()
        t0 = time.monotonic()
        time.sleep(5.0)
        b = counters()
        t1 = time.monotonic()
        records = int(b["records"]) - int(a["records"])
        lost = int(b["lost"]) - int(a["lost"])
        print("RESULT %f %d %d" % (records / (t1 - t0), lost, int(b["malformed_packets"])), flush=True)
    finally:
        proc.terminate()
        proc.wait(timeout=20)
        os.unlink(f.name)


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--one":
        measure_here(float(sys.argv[2]), int(sys.argv[3]))
        sys.exit(0)
    rates = [float(r) for r in sys.argv[1:]] or [1000, 4000, 7000, 7812]
    print("%10s %14s %8s %10s" % ("sent [Hz]", "received [Hz]", "lost", "malformed"))
    for r in rates:
        port = random.randint(30000, 60000)
        env = dict(os.environ, ROS_MASTER_URI="http://localhost:%d" % port)
        out = subprocess.run([sys.executable, __file__, "--one", str(r), str(port)], env=env, capture_output=True, text=True)
        line = [l for l in out.stdout.splitlines() if l.startswith("RESULT")]
        if not line:
            print("%10.0f  measurement failed: %s" % (r, (out.stderr or out.stdout)[-300:]))
            continue
        got, lost, bad = line[0].split()[1:]
        print("%10.0f %14.1f %8s %10s" % (r, float(got), lost, bad), flush=True)
