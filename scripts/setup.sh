#!/usr/bin/env bash
# Installs the Debian packages mimic needs (when missing) and builds it into build/.
# Idempotent: a second run installs nothing and only rebuilds what changed.
#   bash scripts/setup.sh            # Release build
#   BUILD_TYPE=Debug bash scripts/setup.sh
#   BUILD_TYPE=asan bash scripts/setup.sh   # AddressSanitizer + UBSan, into build-asan/
#   MIMIC_WITH_ROS=1 bash scripts/setup.sh  # also the ROS 1 packages and the ROS bridge
#                                           # (-DMIMIC_WITH_ROS=ON; docs/ros.md)
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libopencv-dev libceres-dev libgflags-dev libgoogle-glog-dev
  nlohmann-json3-dev libyaml-cpp-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
  libcpp-httplib-dev  # mimic_teleop --web: the operator page's HTTP server
  chromium            # the operator page's browser test (tests/tools/web_browser_test.sh)
)
# The ROS 1 bridge (docs/ros.md), only when asked: Debian bookworm's ROS 1 (Noetic era, roscpp
# 1.15). ros-core-dev: roscpp and the message headers; ros-core: roscore and rostopic (the test);
# python3-catkin-pkg: catkin's CMake scripts, which the packages' configs run, need it.
CMAKE_ROS=()
if [ "${MIMIC_WITH_ROS:-0}" = 1 ]; then
  PACKAGES+=(
    ros-core-dev ros-core python3-catkin-pkg
    libroscpp-dev libtf2-ros-dev libtf2-msgs-dev libgeometry-msgs-dev libsensor-msgs-dev
    libnav-msgs-dev libdiagnostic-msgs-dev libtrajectory-msgs-dev libactionlib-msgs-dev
  )
  CMAKE_ROS=(-DMIMIC_WITH_ROS=ON)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

BUILD_TYPE="${BUILD_TYPE:-Release}"
JOBS="${JOBS:-2}"
if [ "$BUILD_TYPE" = asan ]; then
  # Optimized with debug info, every target with -fsanitize=address,undefined (CMakeLists.txt).
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMIMIC_SANITIZE=ON "${CMAKE_ROS[@]}"
  cmake --build build-asan -j"$JOBS"
else
  cmake -S . -B build -DCMAKE_BUILD_TYPE="$BUILD_TYPE" "${CMAKE_ROS[@]}"
  cmake --build build -j"$JOBS"
fi
