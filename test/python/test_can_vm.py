"""The Ranger driver against a real kernel CAN stack, with can-utils as the independent peer.

This kernel has no AF_CAN, so the test boots a throwaway VM (qemu, TCG) with Debian's stock kernel, loads
can/can-raw/can-dev/vcan, and runs the driver probe, candump and cansend inside it (test/can_vm/vm_init.sh).
The verdict is computed here from what the VM prints on its serial console. Where the host itself can make
vcan0, the same probe and script could run directly; the VM is the portable path. If the VM cannot start
(no kernel image, no qemu) the test is reported SKIPPED with the reason, never passed.
"""
import gzip
import os
import pathlib
import re
import shutil
import statistics
import subprocess
import tempfile

import pytest

HERE = pathlib.Path(__file__).resolve().parent
VM_DIR = pathlib.Path(os.environ.get("FW_CAN_VM_DIR", "/nonexistent"))
from conftest import built_tool

PROBE = built_tool("ranger_vm_probe", "FW_VM_PROBE") or ""
BUSYBOX_APPLETS = ["sh", "mount", "insmod", "ip", "sleep", "cat", "kill", "touch", "poweroff", "echo", "date"]


def _libs(binary):
    out = subprocess.run(["ldd", binary], capture_output=True, text=True, check=True).stdout
    return [m.group(1) for m in re.finditer(r"(/\S+) \(0x", out)]


def _build_initramfs(root):
    (root / "bin").mkdir(parents=True)
    for d in ("proc", "sys", "tmp", "modules", "dev"):
        (root / d).mkdir()
    shutil.copy("/bin/busybox", root / "bin/busybox")
    for a in BUSYBOX_APPLETS:
        os.symlink("busybox", root / "bin" / a)
    for tool in (shutil.which("candump"), shutil.which("cansend"), PROBE):
        shutil.copy(tool, root / "bin" / os.path.basename(tool))
        for lib in _libs(tool):
            # system libraries keep their path; the project's own (under the workspace, which may be in /tmp
            # where the VM mounts a tmpfs) go to /usr/local/lib, which vm_init.sh puts on LD_LIBRARY_PATH
            system = lib.startswith(("/lib", "/usr/lib"))
            dest = root / lib.lstrip("/") if system else root / "usr/local/lib" / os.path.basename(lib)
            dest.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(lib, dest)
    for m in ("can", "can-raw", "can-dev", "vcan"):
        shutil.copy(VM_DIR / f"{m}.ko", root / "modules" / f"{m}.ko")
    shutil.copy(HERE.parent / "can_vm" / "vm_init.sh", root / "init")
    os.chmod(root / "init", 0o755)
    files = subprocess.run(["find", "."], cwd=root, capture_output=True, text=True, check=True).stdout
    cpio = subprocess.run(["/bin/busybox", "cpio", "-o", "-H", "newc"], cwd=root, input=files.encode(),
                          capture_output=True, check=True).stdout
    image = root.parent / "initrd.gz"
    image.write_bytes(gzip.compress(cpio))
    return image


@pytest.fixture(scope="module")
def vm_output():
    missing = [p for p in (VM_DIR / "vmlinuz", pathlib.Path("/bin/busybox")) if not p.exists()]
    if missing or not shutil.which("qemu-system-x86_64") or not PROBE or not os.path.exists(PROBE):
        pytest.skip(f"CAN VM cannot start here: missing {missing or 'qemu-system-x86_64 or the probe binary'} "
                    "(scripts/setup.sh prepares the kernel)")
    with tempfile.TemporaryDirectory() as d:
        image = _build_initramfs(pathlib.Path(d) / "root")
        run = subprocess.run(["timeout", "300", "qemu-system-x86_64", "-accel", "tcg", "-m", "256", "-kernel",
                              str(VM_DIR / "vmlinuz"), "-initrd", str(image), "-append",
                              "console=ttyS0 quiet panic=-1", "-nographic", "-no-reboot"],
                             capture_output=True, text=True, errors="replace")
    out = run.stdout.replace("\r", "")
    if "VM_DONE" not in out:
        pytest.fail("VM did not finish (rc %d):\n%s" % (run.returncode, out[-3000:]))
    assert "VM_ERROR" not in out, out[-3000:]
    return out


def _frames(out, part=None):
    """(time, id, payload) from candump: part 0 before the interface went down, 1 after it came up, None both."""
    dump = out.split("VM_DUMP_BEGIN", 1)[1].split("VM_DUMP_END", 1)[0]
    if part is not None:
        dump = dump.split("VM_DUMP_SPLIT", 1)[part]
    frames = []
    for m in re.finditer(r"\((\d+\.\d+)\) vcan0 ([0-9A-F]{3})#([0-9A-F]*)", dump):
        frames.append((float(m.group(1)), int(m.group(2), 16), m.group(3)))
    return frames


def _probe(out, key):
    return float(re.search(key + r" (\d+\.\d+)", out).group(1))


def _report(out):
    line = re.search(r"PROBE_REPORT (.*)", out).group(1)
    return {k: float(v) for k, v in (kv.split("=") for kv in line.split())}


HOST_IDS = {0x111, 0x141, 0x421}
INJECTED_IDS = {0x211, 0x221, 0x231, 0x291, 0x361}


def test_only_expected_ids(vm_output):
    ids = {i for _, i, _ in _frames(vm_output)}
    assert ids <= HOST_IDS | INJECTED_IDS, f"unexpected ids {sorted(hex(i) for i in ids - HOST_IDS - INJECTED_IDS)}"
    assert {0x111, 0x421} <= ids


def test_motion_frames_every_20_ms(vm_output):
    times = [t for t, i, _ in _frames(vm_output) if i == 0x111]
    gaps = [b - a for a, b in zip(times, times[1:])]
    assert len(gaps) > 50
    med = statistics.median(gaps)
    p95 = sorted(gaps)[int(0.95 * len(gaps))]
    print(f"0x111: {len(times)} frames, median period {med * 1e3:.2f} ms, 95th percentile {p95 * 1e3:.2f} ms")
    assert 0.018 <= med <= 0.022
    assert p95 <= 0.040  # software-emulated VM: allow scheduling jitter, not a missed period


def test_payload_then_zero_frames_after_the_timeout(vm_output):
    frames = _frames(vm_output)
    stop = _probe(vm_output, "PROBE_COMMAND_STOP")
    before = [p for t, i, p in frames if i == 0x111 and t < stop]
    # 0.3 m/s -> 012C, 0.2 rad/s at R = 1.5 m -> inner wheel atan(0.247 / (1.5 - 0.182)) = 0.185 rad -> 00B9
    assert "012C0000000000B9" in before, before[-5:]
    after = [(t, p) for t, i, p in frames if i == 0x111 and t > stop]
    late = [p for t, p in after if t > stop + 0.1 + 0.03]  # cmd_timeout 100 ms plus one period
    assert len(late) > 10
    assert all(p == "0000000000000000" for p in late), set(late)


def test_reenable_after_standby(vm_output):
    frames = _frames(vm_output)
    standby = [t for t, i, p in frames if i == 0x211 and p[2:4] == "00"]
    assert standby, "no standby state injected"
    first = standby[0]
    reenable = [t for t, i, p in frames if i == 0x421 and t > first]
    assert reenable and reenable[0] - first < 0.15, "no 0x421 within 150 ms of the fall back to standby"
    assert all(p.startswith("01") for t, i, p in frames if i == 0x421)
    assert _report(vm_output)["fell_out"] >= 1


def test_feedback_decoded(vm_output):
    r = _report(vm_output)
    assert r["vehicle_state"] == 0 and r["control_mode"] == 1
    assert r["battery"] == pytest.approx(24.0)
    assert r["linear"] == pytest.approx(0.3) and r["angular"] == pytest.approx(0.2)
    assert r["steering"] == pytest.approx(0.185)
    assert r["bms_soc"] == 87 and r["bms_voltage"] == pytest.approx(25.2)
    assert r["bms_current"] == pytest.approx(-1.5) and r["bms_temp"] == pytest.approx(30.5)
    assert r["unknown"] >= 1, "0x231 should be counted as an unknown id"
    assert r["bad_dlc"] >= 1, "a 2-byte 0x211 should be rejected"
    assert r["rejected"] == 0


def test_the_link_goes_down_and_up_while_frames_are_sent(vm_output):
    """vcan0 down for 0.3 s under the driving probe: sends fail (counted, nothing written anywhere else), the
    receive thread, the link's one owner, sees the link gone and reopens it once the interface is back, and
    the 50 Hz stream with the command resumes on the new socket."""
    r = _report(vm_output)
    assert r["send_failures"] >= 1, "no send failed while the interface was down"
    assert r["closes"] >= 1 and r["reopens"] >= 1, r
    assert r["reopens"] <= 5, "the owner reopened a down interface in a loop (%d times)" % r["reopens"]
    before, after = _frames(vm_output, 0), _frames(vm_output, 1)
    assert any(i == 0x111 and p == "012C0000000000B9" for _, i, p in before)
    resumed = [t for t, i, p in after if i == 0x111 and p == "012C0000000000B9"]
    assert len(resumed) > 10, "the command did not resume after the interface came back"
    print(f"link down and up: {int(r['send_failures'])} sends failed, {int(r['reopens'])} reopen(s), "
          f"{len(resumed)} motion frames after")
