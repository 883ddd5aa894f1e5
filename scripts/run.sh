#!/usr/bin/env bash
# The main job. Until the evolution graph exists (issue 5) this builds everything and runs the
# Pareto-core benchmark (hypervolume timing); it will become `roslaunch pgmorl_evolution hopper_v3.launch`.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
"$PGMORL_REPO/scripts/build.sh"
source "$PGMORL_WS/devel/setup.bash"
exec "$PGMORL_WS/devel/lib/pgmorl/bench_hypervolume" "$@"
