#!/usr/bin/env bash
# Installs every Debian 12 package the AquaVis build, tests and benchmarks need.
# Idempotent: packages already present are skipped by apt; safe to run repeatedly.
# Usage: deploy/install-deps.sh            (as root, or with sudo available)
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake pkg-config ninja-build git ca-certificates ccache
  clang-format clang-tidy
  # planner: Eigen, FCL (with octomap), PCL, Ipopt
  libeigen3-dev libfcl-dev liboctomap-dev libccd-dev libpcl-dev coinor-libipopt-dev
  # service: gRPC, protobuf, prometheus-cpp
  libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc grpc-proto
  prometheus-cpp-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev libompl-dev
  python3-sklearn python3-numpy
  # the second-language client test and the Python package (client/python: a venv over
  # Debian's python only, /usr/bin/python3), certificates
  python3-grpcio python3-protobuf python3-venv python3-pip python3-setuptools python3-wheel openssl
  # the ROS 1 bridge (client/ros, AQUAVIS_BUILD_ROS) and its test: roscpp, the messages it
  # speaks, tf2_ros (frames other than ~frame_id), roslaunch (which starts a roscore)
  libroscpp-dev libnav-msgs-dev libsensor-msgs-dev libgeometry-msgs-dev
  libvisualization-msgs-dev libdiagnostic-msgs-dev libtf2-ros-dev python3-roslaunch
  # the ROS command-line tools a ROS user looks at the bridge with (README: rostopic, rosnode)
  python3-rostopic python3-rosnode
  # looking at the CLI's pictures as PNG (rsvg-convert); the 3D viewer's test and screenshots
  # (headless chromium)
  librsvg2-bin chromium
  # man pages from --help (help2man), reading them (man-db), the bash completion's test
  # (bash-completion), `promtool check metrics` on the server's /metrics (prometheus)
  help2man man-db bash-completion prometheus
  # the container image's test (deploy/container/test.sh): podman on a debootstrap base
  podman runc uidmap debootstrap
  # the compose stack (deploy/compose.yaml, deploy/compose/test.sh): name resolution between
  # services on podman's CNI backend
  podman-compose golang-github-containernetworking-plugin-dnsname
)

SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
