#!/usr/bin/env bash
# Installs the Debian packages pgmorl needs (idempotent; a no-op in ~1 s when all are present).
# Usage: scripts/install_deps.sh [--bench] [--rviz]   (--bench: python3-torch for the optional PyTorch reference trainer of bench_mopg/bench_parity; --rviz: rviz)
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
PKGS=(
  build-essential cmake git
  catkin libroscpp-dev ros-message-generation ros-message-runtime
  libstd-msgs-dev ros-std-msgs librosbag-dev python3-rosbag
  librostest-dev python3-rostest python3-roslaunch rosbash rospack-tools
  python3-rostopic python3-rosservice python3-rosnode python3-rosmsg
  libactionlib-dev ros-actionlib-msgs python3-actionlib-msgs
  libvisualization-msgs-dev ros-visualization-msgs python3-visualization-msgs
  libsensor-msgs-dev ros-sensor-msgs python3-sensor-msgs libnav-msgs-dev ros-nav-msgs python3-nav-msgs
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure python3-onnx
  libgtest-dev libeigen3-dev libnlopt-cxx-dev liblapack-dev libyaml-cpp-dev
  libmujoco-dev libqhull-dev
  python3-matplotlib python3-numpy python3-scipy python3-sklearn
  ffmpeg libegl-dev libpng-dev libegl1 libegl-mesa0 libgl1-mesa-dri
)
# optional: --bench adds python3-torch (PyTorch reference trainer, see bench_mopg); --rviz adds rviz (viewer, not for CI)
for a in "$@"; do
  case "$a" in
    --bench) PKGS+=(python3-torch) ;;
    --rviz) PKGS+=(rviz) ;;
  esac
done
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install_deps: all ${#PKGS[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${#missing[@]} packages: ${missing[*]}"
SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install_deps: done"
