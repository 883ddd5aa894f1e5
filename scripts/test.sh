#!/usr/bin/env bash
# The whole test suite: set-up, build, build the tests, run them with ctest.
# The verdict is ctest's (catkin_make run_tests exits 0 even when tests fail).
#   scripts/test.sh [ctest args]          everything: gtests, rostests (real roscore graphs), scripts
#   scripts/test.sh --fast [ctest args]   the library gtests only, which need no roscore (a few
#                                         minutes after a build); the rostests and graph scripts are left out
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
fast=false
if [[ "${1:-}" == --fast ]]; then
  fast=true
  shift
fi
"$PGMORL_REPO/scripts/build.sh"
cd "$PGMORL_WS"
catkin_make tests
set +u  # the catkin/ROS setup scripts read unset variables
source devel/setup.bash
set -u
# every test has a time limit (a hung test fails instead of stalling CI); rostests also have their own
if $fast; then
  # catkin names gtests _ctest_<package>_gtest_<name>; test_loopback starts a roscore of its own
  exec ctest --test-dir build --output-on-failure --timeout 600 -R '_gtest_' -E '_gtest_test_loopback$' "$@"
fi
ctest --test-dir build --output-on-failure --timeout 1500 "$@"
