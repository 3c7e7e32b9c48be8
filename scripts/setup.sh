#!/usr/bin/env bash
# Installs everything fuzzy_walker needs to build, run and test. Safe to run again.
#
# Two branches, chosen from /etc/os-release and the presence of ROS Noetic:
# - Debian 12: Debian's own ROS 1 packages and the tools, with apt.
# - Ubuntu 20.04 with ROS Noetic in /opt/ros/noetic: the ROS side and every keyed dependency with
#   `rosdep install --from-paths` on package.xml; apt only for what rosdep has no key for. No Debian ROS
#   packages, no versioned clang packages.
# Then, on both: the project's venv (scikit-fuzzy for the oracle tests, vermin for the Python 3.8 check, xacro
# on Debian) and a stock kernel for the CAN test VM (downloaded and unpacked, never installed).
#
# FW_SETUP_PLAN=1 prints the plan and installs nothing; FW_OS_RELEASE and FW_NOETIC_DIR point it at another
# os-release file and Noetic folder (test/python/test_setup_plan.py does so with fixture files).
set -euo pipefail
source "$(dirname "$0")/common.sh"
os_release="${FW_OS_RELEASE:-/etc/os-release}"
noetic_dir="${FW_NOETIC_DIR:-/opt/ros/noetic}"
plan="${FW_SETUP_PLAN:-0}"

os_id="$( . "$os_release" && echo "${ID:-}")"
os_version="$( . "$os_release" && echo "${VERSION_ID:-}")"

# what every branch needs from apt (no rosdep key exists for these)
common_apt=(
  python3-venv python3-pip        # the project's venv
  fuzzylite libfuzzylite-dev      # the fuzzylite oracle's CLI and the benchmark's reference library
  qemu-system-x86 busybox-static kmod  # the CAN test VM
  openbox                         # a window manager for rviz screenshots under Xvfb
  tmux                            # the session's terminal mode tried at 80 columns (test_session_e2e.py)
)
if [ "$os_id" = debian ] && [ "$os_version" = 12 ]; then
  branch=debian12
  kernel_meta=linux-image-amd64
  apt_packages=(
    # build and ROS 1: Debian 12's own ROS packages (Debian has no rosdep sources of its own)
    build-essential cmake catkin catkin-tools python3-catkin-pkg python3-rospkg ros-base-dev libeigen3-dev
    libnodelet-dev libnodeletlib-dev libnodeletlib-tools python3-nodelet
    libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
    libtf2-ros-dev libtf2-geometry-msgs-dev libtf2-eigen-dev python3-tf2-ros python3-tf2-geometry-msgs tf2-tools
    libcv-bridge-dev libopencv-dev libdiagnostic-updater-dev libmessage-filters-dev
    ros-std-srvs ros-nav-msgs ros-sensor-msgs ros-geometry-msgs ros-visualization-msgs ros-diagnostic-msgs
    python3-diagnostic-msgs python3-nav-msgs python3-sensor-msgs python3-std-srvs python3-visualization-msgs
    librosbag-dev python3-rosbag rosbash rviz librviz-dev libcurl4-openssl-dev libtinyxml2-dev
    python3-opencv python3-cv-bridge   # pose_detector (MediaPipe takes its images through cv_bridge and cv2)
    ros-robot-state-publisher libdiagnostic-aggregator-dev libdiagnostic-aggregator-tools liburdfdom-tools
    # tests and benchmarks
    googletest libgtest-dev librostest-dev python3-rostest python3-pytest python3-numpy python3-scipy
    python3-matplotlib python3-yaml python3-rosgraph-msgs libbenchmark-dev can-utils xvfb imagemagick python3-skimage
    "${common_apt[@]}"
  )
  use_rosdep=0
  venv_pip=('scikit-fuzzy==0.5.0' 'vermin==1.9.2' 'xacro==2.1.1')  # Debian packages no xacro
  mediapipe_pip=('mediapipe==0.10.21' 'protobuf>=4.25.3,<5')
elif [ "$os_id" = ubuntu ] && [ "$os_version" = 20.04 ]; then
  if [ ! -f "$noetic_dir/setup.bash" ]; then
    echo "setup: Ubuntu 20.04 without ROS Noetic ($noetic_dir/setup.bash is missing): install ros-noetic-ros-base" \
         "(http://wiki.ros.org/noetic/Installation/Ubuntu), then run this again" >&2
    exit 2
  fi
  branch=ubuntu2004-noetic
  kernel_meta=linux-image-generic
  apt_packages=(python3-rosdep build-essential "${common_apt[@]}")
  use_rosdep=1
  venv_pip=('scikit-fuzzy==0.5.0' 'vermin==1.9.2')  # xacro comes from rosdep (ros-noetic-xacro)
  # Python 3.8: 0.10.11 is the last MediaPipe with cp38 wheels (it ships the same two pose models)
  mediapipe_pip=('mediapipe==0.10.11' 'protobuf>=3.11,<4')
else
  echo "setup: unsupported system '$os_id $os_version' (from $os_release): Debian 12, or Ubuntu 20.04 with" \
       "ROS Noetic. Elsewhere install package.xml's dependencies by hand (rosdep install --from-paths)." >&2
  exit 2
fi

mediapipe_deps=('absl-py==2.1.0' 'attrs>=19.1.0' 'flatbuffers>=2.0')

if [ "$plan" = 1 ]; then
  echo "branch: $branch"
  echo "apt: ${apt_packages[*]}"
  [ "$use_rosdep" = 1 ] && echo "rosdep: rosdep install --from-paths $here --ignore-src -y --rosdistro noetic"
  echo "pip: ${venv_pip[*]}"
  echo "pip --no-deps: ${mediapipe_pip[*]} ${mediapipe_deps[*]}"
  echo "kernel: $kernel_meta"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
if ! dpkg -s "${apt_packages[@]}" >/dev/null 2>&1; then
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${apt_packages[@]}"
fi
if [ "$use_rosdep" = 1 ]; then
  set +u
  source "$noetic_dir/setup.bash"
  set -u
  [ -f /etc/ros/rosdep/sources.list.d/20-default.list ] || $SUDO rosdep init
  rosdep update --rosdistro noetic
  rosdep install --from-paths "$here" --ignore-src -y --rosdistro noetic
fi

# The project's own Python environment: the system interpreter and its ROS packages, plus what the system lacks.
[ -x "$venv/bin/python" ] || { mkdir -p "$state" && /usr/bin/python3 -m venv --system-site-packages "$venv"; }
"$venv/bin/pip" install --quiet --disable-pip-version-check "${venv_pip[@]}"
# MediaPipe for pose_detector, without its declared dependencies: those pull jax, jaxlib, sentencepiece,
# sounddevice (other MediaPipe tasks) and opencv-contrib-python, which would shadow the system cv2 that cv_bridge
# is built against. Pose needs only these, with the system's numpy and cv2.
"$venv/bin/pip" install --quiet --disable-pip-version-check --no-deps "${mediapipe_pip[@]}" "${mediapipe_deps[@]}"

# A stock kernel with can, can-raw, can-dev and vcan for the CAN test VM (this host's kernel may have no
# AF_CAN): the metapackage's image and module packages, downloaded and unpacked, never installed.
vmdir="$state/can_vm"
if [ ! -f "$vmdir/vmlinuz" ] || [ ! -f "$vmdir/vcan.ko" ]; then
  mkdir -p "$vmdir"
  tmp="$(mktemp -d)"
  kpkg="$(apt-cache depends "$kernel_meta" 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}' || true)"
  if [ -z "$kpkg" ]; then
    echo "setup: apt knows no kernel behind $kernel_meta; the CAN VM test cannot run (run_tests.sh will say so)" >&2
  else
    kver="${kpkg#linux-image-}"
    pkgs=("$kpkg")
    # Ubuntu keeps the modules in packages of their own (CAN drivers are in -extra)
    [ "$branch" = ubuntu2004-noetic ] && pkgs+=("linux-modules-$kver" "linux-modules-extra-$kver")
    if (cd "$tmp" && apt-get download "${pkgs[@]}" >/dev/null 2>&1); then
      for deb in "$tmp"/*.deb; do dpkg-deb -x "$deb" "$tmp/x"; done
      "$here/scripts/can_vm_kernel.sh" "$tmp/x" "$vmdir" || echo "setup: the kernel package lacked a CAN module" >&2
    else
      echo "setup: could not download ${pkgs[*]}; the CAN VM test cannot run (run_tests.sh will say so)" >&2
    fi
  fi
  rm -rf "$tmp"
fi
echo "setup: dependencies installed ($branch)"
