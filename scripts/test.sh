#!/usr/bin/env bash
# The whole test suite: set-up, build, build the tests, run them with ctest.
# The verdict is ctest's (catkin_make run_tests always exits 0, ros_stack.md P2).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
"$PGMORL_REPO/scripts/build.sh"
cd "$PGMORL_WS"
catkin_make tests
set +u  # the catkin/ROS setup scripts read unset variables
source devel/setup.bash
set -u
ctest --test-dir build --output-on-failure "$@"
