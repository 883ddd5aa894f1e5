#!/usr/bin/env bash
# Installs dependencies, generates the workspace and builds everything in Release
# (-O3 -march=native, warnings on).  Usage: scripts/build.sh [extra catkin_make args]
# Set PGMORL_WS to build in another workspace folder.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
"$PGMORL_REPO/scripts/install_deps.sh"
"$PGMORL_REPO/scripts/make_ws.sh" "$PGMORL_WS" >/dev/null
cd "$PGMORL_WS"
mkdir -p "$ROS_HOME"
catkin_make -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O3 -march=native -DNDEBUG" \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 "$@"
