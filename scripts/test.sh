#!/usr/bin/env bash
# The whole test suite: set-up, build, build the tests, run them with ctest.
# The verdict is ctest's (catkin_make run_tests exits 0 even when tests fail).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
"$PGMORL_REPO/scripts/build.sh"
cd "$PGMORL_WS"
catkin_make tests
set +u  # the catkin/ROS setup scripts read unset variables
source devel/setup.bash
set -u
# every test has a time limit (a hung test fails instead of stalling CI); rostests also have their own
ctest --test-dir build --output-on-failure --timeout 1500 "$@"
