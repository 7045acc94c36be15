#!/usr/bin/env bash
# Installs the Debian 12 packages sar_slam needs to build, test and run.
# Idempotent and non-interactive: packages already present are not touched.
set -euo pipefail

PACKAGES=(
  # ROS 1 from Debian (installs under /usr, no /opt/ros)
  ros-base-dev catkin catkin-lint ros-message-generation ros-message-runtime
  libstd-msgs-dev libgeometry-msgs-dev libsensor-msgs-dev libnav-msgs-dev
  libvisualization-msgs-dev libstereo-msgs-dev libdiagnostic-msgs-dev libtf2-msgs-dev
  libstd-srvs-dev libtf2-ros-dev libtf2-geometry-msgs-dev librosbag-dev python3-rosbag
  libcv-bridge-dev libimage-transport-dev libcamera-info-manager-dev libcamera-calibration-parsers-dev libdiagnostic-updater-dev
  liblaser-geometry-dev libpcl-conversions-dev ros-robot-state-publisher
  python3-rostest librostest-dev rviz python3-tf2-ros libmessage-filters-dev
  # message definitions for rostopic echo of /diagnostics and /map (the README's commands)
  python3-diagnostic-msgs python3-nav-msgs python3-geometry-msgs python3-sensor-msgs
  # algorithms
  libeigen3-dev libopencv-dev libpcl-dev liboctomap-dev libompl-dev liburdfdom-dev libyaml-cpp-dev
  # the executables' allocator (CMakeLists.txt)
  libjemalloc-dev
  # real stereo calibration pairs (/usr/share/mrpt/datasets/stereo-calib) for the stereo_calibrate test
  mrpt-common
  # build and test
  build-essential cmake libgtest-dev python3-yaml python3-numpy
  # rendering rviz headless and taking screenshots
  xvfb libgl1-mesa-dri x11-apps imagemagick
)

missing=()
for p in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install_deps: all ${#PACKAGES[@]} Debian packages are present"
  exit 0
fi

if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    SUDO=sudo
  else
    echo "install_deps: ${#missing[@]} packages are missing: ${missing[*]}" >&2
    echo "install_deps: run 'sudo make deps' (or as root) to install them." >&2
    exit 1
  fi
else
  SUDO=
fi

echo "install_deps: installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
