#!/usr/bin/env bash
# Installs every Debian 12 package adit needs to build, test and run.
# Idempotent: packages already present are left alone. Run as root.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake pkg-config git
  # tests (clang and its runtime: the scenario loader's libFuzzer target)
  libgtest-dev libgmock-dev clang libclang-rt-14-dev
  # math and dynamics
  libeigen3-dev libbullet-dev
  # autonomy: map, planning, collision checks (OMPL's CMake config needs boost + ode)
  liboctomap-dev libompl-dev libfcl-dev octomap-tools
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libode-dev
  # rendering, meshes, video
  libosmesa6-dev libassimp-dev libavcodec-dev libavformat-dev libswscale-dev libavutil-dev
  # scenarios
  liblua5.4-dev
  # the companion protocol (C++ and the Python client) and the Python client's arrays
  libprotobuf-dev protobuf-compiler python3-protobuf python3-numpy
  # ROS 1 (Debian's own): roscpp and the message packages adit-ros publishes, librosbag and
  # the markers for adit run --bag, the message definitions and gencpp/genpy for the
  # messages adit carries, roscore and rospy, rostopic, tf2 and rosbag's Python API (tests)
  libroscpp-core-dev libroscpp-dev libstd-msgs-dev libgeometry-msgs-dev libsensor-msgs-dev
  libnav-msgs-dev libros-rosgraph-msgs-dev libtf2-msgs-dev libvisualization-msgs-dev librosbag-dev
  ros-std-msgs ros-geometry-msgs python3-rosbag
  # rviz drawing a bag under a virtual X server, and its screenshot (tests)
  rviz xvfb x11-apps
  python3-genmsg python3-gencpp python3-genpy ros-core python3-rospy python3-rostopic
  python3-std-msgs python3-geometry-msgs python3-rosgraph-msgs python3-sensor-msgs python3-tf2-ros
  # report files; sweep plots (gnuplot draws the PNGs); the Slurm job-array test
  nlohmann-json3-dev gnuplot-nox slurm-wlm munge
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run as root (or with sudo) to install them" >&2
  exit 2
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
