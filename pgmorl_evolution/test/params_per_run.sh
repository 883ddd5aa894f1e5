#!/usr/bin/env bash
# Parameters belong to one run: on a long-lived master (a roscore the user keeps, and points runs at),
# a second run.launch must not inherit the first's launch arguments. run.launch's nodes clear their
# private namespace when they start (clear_params), so a setting given to one run (num_tasks:=7) is
# gone in the next run that does not give it.
# The runs here end at once (no learners: evolution_node refuses to start), which is enough: roslaunch
# sets every node's parameters on the master before it starts the nodes, and they stay there after.
# Usage: params_per_run.sh DEVEL_SETUP_BASH
set -uo pipefail
# shellcheck source=graph_test_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/graph_test_lib.sh"
source_workspace params_per_run.sh "${1:-}"
WORK=$(mktemp -d /tmp/pgmorl_params.XXXXXX)
export ROS_HOME=$WORK/ros_home ROS_LOG_DIR=$WORK/ros_log ROS_IP=127.0.0.1
PORT=$((20000 + ($$ * 7) % 20000))
export ROS_MASTER_URI=http://127.0.0.1:$PORT
master=""
cleanup() {
  local rc=$?
  [[ -n $master ]] && kill_tree KILL "$master"
  [[ $rc -ne 0 ]] && tail -n 30 "$WORK"/*.log 2>/dev/null
  rm -rf "$WORK"
  exit "$rc"
}
trap cleanup EXIT
setsid roscore -p "$PORT" >"$WORK/master.log" 2>&1 &
master=$!
for ((i = 0; i < 150; ++i)); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done
rosparam list >/dev/null 2>&1 || fail "the master on port $PORT did not come up"
CHECKED=$(rospack find pgmorl_evolution)/scripts/launch_checked.sh
ARGS=(problem:=swimmer_v2 num_learners:=0 record:=false markers:=false "output_dir:=$WORK/run")
"$CHECKED" pgmorl_evolution run.launch "${ARGS[@]}" num_tasks:=7 >"$WORK/first.log" 2>&1
[[ "$(rosparam get /evolution_node/num_tasks 2>/dev/null)" == 7 ]] ||
  fail "the first run's num_tasks:=7 did not reach the master (the test's premise)"
grep -q "this run's master" "$WORK/first.log" && fail "launch_checked.sh did not use the master the user named"
"$CHECKED" pgmorl_evolution run.launch "${ARGS[@]}" >"$WORK/second.log" 2>&1
if v=$(rosparam get /evolution_node/num_tasks 2>/dev/null); then
  fail "the second run inherited the first's num_tasks ($v)"
fi
rosparam get /evolution_node/output_dir >/dev/null 2>&1 || fail "the second run's own parameters are missing"
echo "params_per_run: PASSED: num_tasks:=7 of the first run is not a parameter of the second"
