#!/usr/bin/env bash
# A run whose master goes away ends with a clear error instead of hanging: the tiny MO-Swimmer-v2
# run on a master the user keeps (roscore started here, named by ROS_MASTER_URI); once the run has
# checkpointed a stage the master is SIGKILLed. Checked: launch_checked.sh ends within 120 s with a
# non-zero status, evolution_node's last words name the master, and the checkpoint is intact, so
# resume:=true on a new master finishes the run.
# Usage: master_gone.sh DEVEL_SETUP_BASH
set -uo pipefail
# shellcheck source=graph_test_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/graph_test_lib.sh"
source_workspace master_gone.sh "${1:-}"
WORK=$(mktemp -d /tmp/pgmorl_master_gone.XXXXXX)
export ROS_HOME=$WORK/ros_home ROS_LOG_DIR=$WORK/ros_log ROS_IP=127.0.0.1
PORT=$((20000 + ($$ * 13) % 20000))
export ROS_MASTER_URI=http://127.0.0.1:$PORT
sessions=()
cleanup() {
  local rc=$?
  for s in "${sessions[@]}"; do kill_tree KILL "$s"; done
  [[ $rc -ne 0 ]] && tail -n 40 "$WORK"/*.log 2>/dev/null
  rm -rf "$WORK"
  exit "$rc"
}
trap cleanup EXIT
CFG=$WORK/swimmer_gone.yaml
tiny_config "$CFG" gone
CHECKED=$(rospack find pgmorl_evolution)/scripts/launch_checked.sh
ARGS=(problem:=swimmer_v2 "config:=$CFG" profile:=gone seed:=0 record:=false markers:=false num_learners:=1
  "output_dir:=$WORK/run")
setsid roscore -p "$PORT" >"$WORK/master.log" 2>&1 &
sessions+=($!)
master=$!
for ((i = 0; i < 150; ++i)); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done
rosparam list >/dev/null 2>&1 || fail "the master on port $PORT did not come up"
setsid "$CHECKED" pgmorl_evolution run.launch "${ARGS[@]}" >"$WORK/run.log" 2>&1 &
run=$!
sessions+=($run)
for ((i = 0; i < 600; ++i)); do
  [[ -f $WORK/run/checkpoint.bin ]] && break
  kill -0 "$run" 2>/dev/null || fail "the run ended before its first checkpoint"
  sleep 0.2
done
[[ -f $WORK/run/checkpoint.bin ]] || fail "no checkpoint within 120 s"
grep -q "this run's master" "$WORK/run.log" && fail "launch_checked.sh did not use the master the user named"
echo "master_gone: killing the master after the first checkpoint"
t0=$SECONDS
kill_tree KILL "$master"
for ((i = 0; i < 600; ++i)); do
  kill -0 "$run" 2>/dev/null || break
  sleep 0.2
done
kill -0 "$run" 2>/dev/null && fail "the run was still going 120 s after its master was killed"
wait "$run"
rc=$?
echo "master_gone: the run ended $((SECONDS - t0)) s after the master, exit status $rc"
[[ $rc -ne 0 ]] || fail "the run exited 0 although its master went away"
grep -q "evolution_node: the ROS master at $ROS_MASTER_URI is gone" "$WORK/run.log" ||
  fail "evolution_node did not say that its master went away"
[[ -f $WORK/run/run_summary.txt ]] && fail "a run_summary.txt marks the unfinished run finished"
# the checkpoint survived: the run resumes (on a master of its own now) and finishes
unset ROS_MASTER_URI
timeout 400 "$CHECKED" pgmorl_evolution run.launch "${ARGS[@]}" resume:=true >"$WORK/resume.log" 2>&1 ||
  fail "the resume after the master's loss failed (exit $?)"
[[ -f $WORK/run/run_summary.txt ]] || fail "the resumed run wrote no run_summary.txt"
echo "master_gone: PASSED"
