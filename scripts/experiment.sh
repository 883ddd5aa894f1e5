#!/usr/bin/env bash
# Runs an experiment plan: installs, builds, then `pgmorl_experiment PLAN` (one run at a time on all
# cores, niced; finished runs skipped, interrupted ones resumed; a results row per finished run).
# Usage: scripts/experiment.sh PLAN.yaml [--dry-run]     e.g. scripts/experiment.sh config/plans/quick_demo.yaml
# Plans: config/plans/*.yaml (format in pgmorl_evolution/include/pgmorl_evolution/experiment.h).
# Exit status: 0 all runs finished, 1 a run failed, 2 bad plan, 130 interrupted.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
[[ $# -ge 1 ]] || { echo "usage: scripts/experiment.sh PLAN.yaml [--dry-run]" >&2; exit 2; }
mkdir -p "$PGMORL_WS"
"$PGMORL_REPO/scripts/build.sh" > "$PGMORL_WS/experiment_build.log" 2>&1 || {
  tail -40 "$PGMORL_WS/experiment_build.log"; echo "experiment.sh: the build failed (log: $PGMORL_WS/experiment_build.log)" >&2; exit 2; }
set +u  # the catkin/ROS setup scripts read unset variables
source "$PGMORL_WS/devel/setup.bash"
set -u
export PGMORL_LAUNCHER="$PGMORL_REPO/pgmorl_evolution/scripts/launch_checked.sh"
exec "$PGMORL_WS/devel/lib/pgmorl_evolution/pgmorl_experiment" "$@"
