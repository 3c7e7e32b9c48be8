"""scripts/setup.sh picks its branch from os-release and Noetic's presence (fixture os-release files, plan mode:
nothing is installed), and scripts/can_vm_kernel.sh finds the CAN VM's modules by name in both kernels' layouts."""
import lzma
import os
import subprocess

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
FIXTURES = os.path.join(ROOT, "test", "fixtures", "os-release")
DEBIAN_ROS = ("ros-base-dev", "libnodelet-dev", "rviz", "ros-robot-state-publisher", "libdiagnostic-aggregator-dev")


def plan(os_release, noetic_dir):
    env = dict(os.environ, FW_SETUP_PLAN="1", FW_OS_RELEASE=os.path.join(FIXTURES, os_release),
               FW_NOETIC_DIR=str(noetic_dir))
    p = subprocess.run([os.path.join(ROOT, "scripts", "setup.sh")], env=env, capture_output=True, text=True, timeout=60)
    lines = dict(line.split(": ", 1) for line in p.stdout.splitlines() if ": " in line)
    return p.returncode, lines, p.stderr


def test_debian12_installs_debians_own_ros(tmp_path):
    rc, p, err = plan("debian12", tmp_path / "no_noetic")
    assert rc == 0, err
    assert p["branch"] == "debian12"
    apt = p["apt"].split()
    assert all(k in apt for k in DEBIAN_ROS)
    assert "rosdep" not in p
    assert "xacro==2.1.1" in p["pip"].split()  # Debian packages no xacro
    assert "mediapipe==0.10.21" in p["pip --no-deps"].split()  # Python 3.11's wheel, with the pose models
    assert {"python3-opencv", "python3-cv-bridge", "python3-skimage"} <= set(apt)
    assert p["kernel"] == "linux-image-amd64"


def test_ubuntu2004_with_noetic_uses_rosdep_and_apt_only_for_what_has_no_key(tmp_path):
    (tmp_path / "setup.bash").write_text("")
    rc, p, err = plan("ubuntu2004", tmp_path)
    assert rc == 0, err
    assert p["branch"] == "ubuntu2004-noetic"
    apt = p["apt"].split()
    assert not any(k in apt for k in DEBIAN_ROS), "Debian's ROS packages on Ubuntu: %s" % apt
    assert not any(k.startswith(("ros-", "libclang-rt", "clang-")) or k[-1].isdigit() and "clang" in k for k in apt), apt
    for needed in ("python3-venv", "fuzzylite", "libfuzzylite-dev", "qemu-system-x86", "busybox-static", "kmod"):
        assert needed in apt
    assert p["rosdep"].startswith("rosdep install --from-paths " + ROOT) and "--ignore-src" in p["rosdep"]
    assert "xacro" not in p["pip"]  # from rosdep there (ros-noetic-xacro)
    assert "mediapipe==0.10.11" in p["pip --no-deps"].split()  # the last wheel for Noetic's Python 3.8
    assert p["kernel"] == "linux-image-generic"


@pytest.mark.parametrize("os_release,noetic,message", [
    ("ubuntu2004", False, "without ROS Noetic"),
    ("ubuntu2204", True, "unsupported system 'ubuntu 22.04'"),
])
def test_other_systems_are_refused_with_the_reason(tmp_path, os_release, noetic, message):
    if noetic:
        (tmp_path / "setup.bash").write_text("")
    rc, p, err = plan(os_release, tmp_path)
    assert rc == 2 and "branch" not in p
    assert message in err


def fake_kernel(root, version, layout):
    """An unpacked kernel package: Debian 6.1 (xz modules, can-dev in dev/) or Ubuntu 5.4 (plain, can-dev in can/)."""
    (root / "boot").mkdir(parents=True)
    (root / "boot" / ("vmlinuz-" + version)).write_bytes(b"kernel image " + version.encode())
    mod = root / "lib" / "modules" / version / "kernel"
    paths = {"can": "net/can/can.ko", "can-raw": "net/can/can-raw.ko", "vcan": "drivers/net/can/vcan.ko",
             "can-dev": "drivers/net/can/dev/can-dev.ko" if layout == "debian" else "drivers/net/can/can-dev.ko"}
    for name, rel in paths.items():
        path = mod / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        body = ("module " + name).encode()
        if layout == "debian":
            path.with_name(path.name + ".xz").write_bytes(lzma.compress(body))
        else:
            path.write_bytes(body)


@pytest.mark.parametrize("layout,version", [("debian", "6.1.0-28-amd64"), ("ubuntu", "5.4.0-150-generic")])
def test_kernel_modules_are_found_by_name_in_either_layout(tmp_path, layout, version):
    fake_kernel(tmp_path / "x", version, layout)
    out = tmp_path / "vm"
    p = subprocess.run([os.path.join(ROOT, "scripts", "can_vm_kernel.sh"), str(tmp_path / "x"), str(out)],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    assert (out / "vmlinuz").read_bytes() == b"kernel image " + version.encode()
    for m in ("can", "can-raw", "can-dev", "vcan"):
        assert (out / (m + ".ko")).read_bytes() == ("module " + m).encode()


def test_a_missing_module_is_named(tmp_path):
    fake_kernel(tmp_path / "x", "5.4.0-150-generic", "ubuntu")
    os.unlink(tmp_path / "x" / "lib" / "modules" / "5.4.0-150-generic" / "kernel" / "drivers" / "net" / "can" / "vcan.ko")
    p = subprocess.run([os.path.join(ROOT, "scripts", "can_vm_kernel.sh"), str(tmp_path / "x"), str(tmp_path / "vm")],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 1 and "vcan.ko" in p.stderr
