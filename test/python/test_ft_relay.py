"""The bench's floor (bench/ft_relay) at its start: it waits for the simulated sensor's calibration page for a
time, not a count of fast-failing tries, because the bench's roslaunch brings that sensor up many seconds late on
a busy host; past the wait it exits 2 and says why. No ROS needed."""
import http.server
import os
import signal
import socket
import subprocess
import threading
import time

import pytest

from conftest import built_tool

RELAY = built_tool("ft_relay", "FW_BENCH_RELAY") or ""
CALIBRATION = (b'<?xml version="1.0"?><netftCalibration><calsn>FT1</calsn><calcpf>1000000</calcpf>'
               b'<calcpt>1000000</calcpt></netftCalibration>')


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Page(http.server.BaseHTTPRequestHandler):
    def do_GET(self):
        self.send_response(200)
        self.send_header("Content-Type", "text/xml")
        self.send_header("Content-Length", str(len(CALIBRATION)))
        self.end_headers()
        self.wfile.write(CALIBRATION)

    def log_message(self, *args):
        pass


def relay(port, out, *extra):
    return subprocess.Popen([RELAY, "--port", str(free_port()), "--calibration-url",
                             "http://127.0.0.1:%d/netftcalapi.xml" % port, "--wire", "fw_relay_test_%d" % os.getpid(),
                             "--out", out] + list(extra), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


@pytest.fixture
def needs_relay():
    if not os.path.isfile(RELAY):
        pytest.skip("needs the built ft_relay (scripts/build.sh all tests)")


def test_a_sensor_page_that_comes_up_late_is_waited_for(needs_relay, tmp_path):
    port = free_port()
    p = relay(port, str(tmp_path / "records.txt"))
    try:
        time.sleep(8.0)  # longer than the 30 tries of 200 ms that once gave up on a refused connection
        assert p.poll() is None, p.communicate()[0]
        server = http.server.HTTPServer(("127.0.0.1", port), Page)
        threading.Thread(target=server.serve_forever, daemon=True).start()
        time.sleep(3.0)
        assert p.poll() is None, p.communicate()[0]
        server.shutdown()
        p.send_signal(signal.SIGTERM)  # its records written, exit 0
        out, _ = p.communicate(timeout=30)
        assert p.returncode == 0, out
        assert os.path.isfile(str(tmp_path / "records.txt"))
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()


def test_past_the_wait_it_exits_2_and_says_why(needs_relay, tmp_path):
    p = relay(free_port(), str(tmp_path / "records.txt"), "--calibration-wait", "1")
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 2 and "calibration unavailable after 1 s" in out, out
    bad = relay(free_port(), str(tmp_path / "records.txt"), "--calibration-wait", "0")
    out, _ = bad.communicate(timeout=60)
    assert bad.returncode != 0 and "usage" in out, out
