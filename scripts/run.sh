#!/usr/bin/env bash
# The main job: installs, builds, then runs PGMORL on MO-Hopper-v3 with the quick profile
# (`roslaunch pgmorl_evolution hopper_v3.launch`; 15 tasks on 2 learners, 100 iterations of 2048 env
# steps per task). Extra arguments go to roslaunch, e.g. `scripts/run.sh profile:=paper seed:=1`.
# Output (reference text layout per stage, archive policies + manifest, front.bag):
# ~/pgmorl_runs/hopper_v3_<profile>/<algorithm>/<seed>/ unless output_dir:=... is given.
# Exit status: 0 for a finished run, 1 when evolution_node refused its arguments or failed.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
# PGMORL_SKIP_BUILD=1: use the workspace as it is (tests run this script against the built tree)
[[ "${PGMORL_SKIP_BUILD:-0}" == 1 ]] || "$PGMORL_REPO/scripts/build.sh"
set +u  # the catkin/ROS setup scripts read unset variables
source "$PGMORL_WS/devel/setup.bash"
set -u
# launch_checked.sh: roslaunch, but exit status 1 when evolution_node fails (roslaunch alone says 0)
# The main job reruns in its folder: unless resume:= or overwrite:= is given, it starts afresh over an
# earlier run there (evolution_node alone refuses to replace a run without overwrite:=true).
args=("$@")
[[ " $* " == *" resume:="* || " $* " == *" overwrite:="* ]] || args+=("overwrite:=true")
exec "$PGMORL_REPO/pgmorl_evolution/scripts/launch_checked.sh" pgmorl_evolution hopper_v3.launch "${args[@]}"
