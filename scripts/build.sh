#!/usr/bin/env bash
# Installs dependencies, generates the workspace and builds everything in Release
# (-O3 -march=$PGMORL_MARCH, warnings on).  Usage: scripts/build.sh [extra catkin_make args]
# Set PGMORL_WS to build in another workspace folder.
#
# The instruction set is fixed, not the build machine's: -march=x86-64-v3 (AVX2 + FMA) by default, so
# the same commit and seed give the same bits on every x86-64 machine that has AVX2. With
# -march=native the compiler picks vector widths by CPU (AVX-512 or not), which changes summation
# orders and so the fronts. PGMORL_MARCH=native (or any -march value) opts in, e.g. for speed;
# docs/RESULTS.md ("Instruction set") gives what it measured.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
"$PGMORL_REPO/scripts/install_deps.sh"
"$PGMORL_REPO/scripts/make_ws.sh" "$PGMORL_WS" >/dev/null
march=${PGMORL_MARCH:-x86-64-v3}
if [[ ! "$march" =~ ^[A-Za-z0-9_.-]+$ ]]; then
  echo "build.sh: PGMORL_MARCH='$march' is not a -march value (e.g. x86-64-v3, native)" >&2
  exit 2
fi
if [[ "$march" == x86-64-v3 ]] && ! grep -qw avx2 /proc/cpuinfo; then
  # a v3 binary would die of an illegal instruction here; v2 runs, but its fronts differ from v3's
  echo "build.sh: this CPU lacks AVX2, so -march=x86-64-v3 binaries cannot run on it; building with" \
    "-march=x86-64-v2 (results differ in the last bits from the AVX2 build's)" >&2
  march=x86-64-v2
fi
cd "$PGMORL_WS"
mkdir -p "$ROS_HOME"
catkin_make -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O3 -march=$march -DNDEBUG" \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 "$@"
