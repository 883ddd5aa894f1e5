#!/usr/bin/env bash
# Two runs on one host, started side by side the way a user starts them (launch_checked.sh with the
# workspace's default environment, ROS_MASTER_URI the stock http://localhost:11311): each gets a
# master of its own on a free port, so neither run's nodes meet the other's.
#   1. Runs A and B (the same tiny MO-Swimmer-v2 run, seed 0, different output folders) start at once.
#   2. Once A has checkpointed a stage, A's whole process tree is SIGKILLed (its roslaunch, its
#      master, its nodes): B must go on and finish.
#   3. A is resumed (resume:=true) and finishes.
# Checked: the two runs named different masters, B finished (exit 0, run_summary.txt) while A was
# killed, A finished after its resume, and both archives (every policy file and the manifest) are
# byte-identical: same seed, same settings, nothing shared.
# Usage: two_runs.sh DEVEL_SETUP_BASH   (ctest passes the workspace's devel/setup.bash)
set -uo pipefail
# shellcheck source=graph_test_lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/graph_test_lib.sh"
unset ROS_MASTER_URI ROS_IP ROS_HOSTNAME
source_workspace two_runs.sh "${1:-}"
[[ "$ROS_MASTER_URI" == http://localhost:11311 ]] || fail "setup.bash gave ROS_MASTER_URI=$ROS_MASTER_URI"
WORK=$(mktemp -d /tmp/pgmorl_two_runs.XXXXXX)
export ROS_HOME=$WORK/ros_home ROS_LOG_DIR=$WORK/ros_log
pids=()
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  for p in "${pids[@]}"; do kill_tree KILL "$p"; done
  if [[ $rc -ne 0 ]]; then
    for f in "$WORK"/*.log; do
      [[ -f $f ]] || continue
      echo "----- last lines of $(basename "$f")"
      tail -n 30 "$f"
    done
  fi
  rm -rf "$WORK"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# the tiny run: 22 iterations of 1024 x 2 env steps per task, 6 tasks, one learner each (2 cores)
CFG=$WORK/swimmer_two.yaml
tiny_config "$CFG" two
CHECKED=$(rospack find pgmorl_evolution)/scripts/launch_checked.sh
ARGS=(problem:=swimmer_v2 "config:=$CFG" profile:=two seed:=0 record:=false markers:=false num_learners:=1)
# start LOG CMD...: in the background, its pid in pids[-1] (kill_tree reaches the whole run)
start() {
  local log=$1
  shift
  setsid -w "$@" >"$log" 2>&1 &
  pids+=($!)
}
master_of() { grep -oE "this run's master is http://[0-9.]+:[0-9]+" "$1" | head -n 1 | sed 's/.* is //'; }

echo "two_runs: starting runs A and B side by side"
t0=$SECONDS
start "$WORK/a.log" timeout 400 "$CHECKED" pgmorl_evolution run.launch "${ARGS[@]}" "output_dir:=$WORK/a"
a_pid=${pids[-1]}
start "$WORK/b.log" timeout 400 "$CHECKED" pgmorl_evolution run.launch "${ARGS[@]}" "output_dir:=$WORK/b"
b_pid=${pids[-1]}
for ((i = 0; i < 600; ++i)); do  # A's first checkpoint: up to 120 s
  [[ -f $WORK/a/checkpoint.bin ]] && break
  kill -0 "$a_pid" 2>/dev/null || fail "run A ended before its first checkpoint"
  sleep 0.2
done
[[ -f $WORK/a/checkpoint.bin ]] || fail "run A wrote no checkpoint within 120 s"
ma=$(master_of "$WORK/a.log")
mb=$(master_of "$WORK/b.log")
echo "two_runs: A's master $ma, B's master $mb; killing A's process group after $((SECONDS - t0)) s"
[[ -n "$ma" && -n "$mb" ]] || fail "a run did not say which master it has"
[[ "$ma" != "$mb" ]] || fail "both runs were given the master $ma"
kill_tree KILL "$a_pid"
wait "$b_pid"
rc=$?
[[ $rc -eq 0 ]] || fail "run B failed (exit $rc) after run A was killed"
[[ -f $WORK/b/run_summary.txt ]] || fail "run B wrote no run_summary.txt"
[[ -f $WORK/a/run_summary.txt ]] && fail "run A has a run_summary.txt although it was killed"
echo "two_runs: B finished after $((SECONDS - t0)) s; resuming A"
timeout 400 "$CHECKED" pgmorl_evolution run.launch "${ARGS[@]}" "output_dir:=$WORK/a" resume:=true \
  >"$WORK/a_resume.log" 2>&1 || fail "resuming run A failed (exit $?)"
grep -q "resumed from" "$WORK/a_resume.log" || fail "run A did not resume from its checkpoint"
[[ -f $WORK/a/run_summary.txt ]] || fail "resumed run A wrote no run_summary.txt"
diff -r "$WORK/a/policies" "$WORK/b/policies" >/dev/null || fail "the archives of A and B differ"
n=$(find "$WORK/a/policies" -name '*.policy' | wc -l)
[[ $n -gt 0 ]] || fail "run A's archive is empty"
echo "two_runs: PASSED: A (killed, resumed) and B have the same archive of $n policies; $((SECONDS - t0)) s"
