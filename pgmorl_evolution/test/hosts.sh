#!/usr/bin/env bash
# Learners on another host, for real: a second network namespace joined to this one by a veth pair
# stands for the other machine (its own interface and address; only the veth link between them).
#   1. Reference: the tiny run (MO-Swimmer-v2, seed 0, warm-up 2 + 10 generations of 2 iterations) on
#      one host, on the loopback: run.launch with 2 learners and their sim_nodes.
#   2. Across hosts: master and evolution_node (run.launch, discover, 1 local learner + sim_node) in
#      this namespace on address A; learners.launch count:=2 (learners + sim_nodes) in the other on
#      address B, started before the run; after the warm-up stage a second learners.launch count:=1
#      joins. Once the late learner has trained for the run, every process of the other namespace is
#      SIGKILLed; the local learner finishes.
# Checked: the learners of B were discovered and trained (their logs), the late learner received a
# task, the run finished (exit 0) with its full budget and no failed task, and its archive (every
# policy file and the manifest) is byte-identical to the reference's. The namespaces and links are
# removed on every exit (trap). Exit 77 (ctest: skipped) with a message where namespaces or veth links
# cannot be made (not root, no `ip`, no CAP_NET_ADMIN).
# Usage: hosts.sh DEVEL_SETUP_BASH   (ctest passes the workspace's devel/setup.bash)
set -uo pipefail
SKIP=77
skip() {
  echo "SKIPPED: $*"
  exit "$SKIP"
}
fail() {
  echo "FAILED: $*"
  exit 1
}
[[ $# -eq 1 && -f "$1" ]] || { echo "usage: $(basename "$0") DEVEL_SETUP_BASH"; exit 2; }
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
# catkin's setup files read unset variables
set +u
# shellcheck disable=SC1090
source "$1"
set -u
command -v ip >/dev/null || skip "no 'ip' command (iproute2): network namespaces cannot be made here"
[[ $(id -u) -eq 0 ]] || skip "not root: network namespaces need CAP_NET_ADMIN"

# names and addresses of our own, so that two runs of the test do not meet
id=$$
NS=pgmh$id
VA=pgma$id
VB=pgmb$id
net="10.$((200 + id % 50)).$(((id / 50) % 250))"
IPA=$net.1
IPB=$net.2
PORT_REF=$((20000 + id % 10000))
PORT=$((PORT_REF + 10000))
WORK=$(mktemp -d /tmp/pgmorl_hosts.XXXXXX)
export ROS_HOME=$WORK/ros_home ROS_LOG_DIR=$WORK/ros_log
pids=()

cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  for p in "${pids[@]}"; do kill -INT -- "-$p" 2>/dev/null; done
  sleep 1
  for p in "${pids[@]}"; do kill -KILL -- "-$p" 2>/dev/null; done
  if ip netns list 2>/dev/null | grep -qw "$NS"; then
    ip netns pids "$NS" 2>/dev/null | xargs -r kill -KILL 2>/dev/null
    ip netns del "$NS" 2>/dev/null
  fi
  ip link del "$VA" 2>/dev/null
  if [[ $rc -ne 0 && $rc -ne $SKIP ]]; then
    for f in "$WORK"/*.log; do
      [[ -f $f ]] || continue
      echo "----- last lines of $(basename "$f")"
      tail -n 40 "$f"
    done
  fi
  rm -rf "$WORK"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

ip netns add "$NS" 2>/dev/null || skip "'ip netns add' failed: network namespaces cannot be made here"
ip link add "$VA" type veth peer name "$VB" 2>/dev/null || skip "'ip link add ... type veth' failed: no veth links here"
ip link set "$VB" netns "$NS" && ip addr add "$IPA/24" dev "$VA" && ip link set "$VA" up &&
  ip netns exec "$NS" ip addr add "$IPB/24" dev "$VB" && ip netns exec "$NS" ip link set "$VB" up &&
  ip netns exec "$NS" ip link set lo up || fail "could not configure the veth pair $VA/$VB"
echo "hosts: namespace $NS, this side $IPA ($VA), the other $IPB ($VB)"

# the tiny run: 22 iterations of 1024 x 2 env steps per task, 6 tasks
CFG=$WORK/swimmer_hosts.yaml
{
  cat "$(rospack find pgmorl)/config/swimmer_v2.yaml"
  echo "profile_hosts: {env_steps_per_task: 45056, warmup_iterations: 2, update_iterations: 2, steps_per_env: 1024, num_envs: 2}"
} >"$CFG"
CHECKED=$(rospack find pgmorl_evolution)/scripts/launch_checked.sh
RUN_ARGS=(problem:=swimmer_v2 "config:=$CFG" profile:=hosts seed:=0 record:=false markers:=false)

# start CMD... in its own process group (so cleanup reaches its children), output to LOG; jobs that
# are not waited for are disowned (no job notices when they are killed)
start() {
  local log=$1
  shift
  setsid -w "$@" >"$log" 2>&1 &
  pids+=($!)
}
start_bg() {
  start "$@"
  disown "${pids[-1]}"
}
wait_for() {  # wait_for SECONDS DESCRIPTION CONDITION...
  local t=$1 what=$2
  shift 2
  for ((i = 0; i < t * 5; ++i)); do
    "$@" && return 0
    sleep 0.2
  done
  fail "$what did not happen within $t s"
}
summary_value() { awk -v k="$2" '$1 == k { print $2 }' "$1/run_summary.txt"; }

# ---- 1. the reference on one host (loopback, its own master) ----
echo "hosts: reference run on one host"
t0=$SECONDS
ROS_IP=127.0.0.1 ROS_MASTER_URI=http://127.0.0.1:$PORT_REF timeout 400 \
  "$CHECKED" pgmorl_evolution run.launch "${RUN_ARGS[@]}" num_learners:=2 "output_dir:=$WORK/ref" \
  >"$WORK/reference.log" 2>&1 || fail "the reference run failed (exit $?)"
[[ -f $WORK/ref/run_summary.txt ]] || fail "the reference run wrote no run_summary.txt"
echo "hosts: reference finished in $((SECONDS - t0)) s"

# ---- 2. across hosts ----
export ROS_MASTER_URI=http://$IPA:$PORT
start_bg "$WORK/master.log" env ROS_IP="$IPA" roscore -p "$PORT"
wait_for 30 "the master on $IPA:$PORT answering" bash -c 'rosnode list >/dev/null 2>&1'
# the other host's learners: everything there sees the master through the veth link only
start_bg "$WORK/hostb.log" ip netns exec "$NS" env ROS_IP="$IPB" \
  roslaunch --screen pgmorl_evolution learners.launch problem:=swimmer_v2 count:=2 prefix:=hostb
wait_for 60 "the learners of $IPB registering" \
  bash -c 'rostopic list 2>/dev/null | grep -q "^/hostb/learner_1/task/feedback$"'
t0=$SECONDS
start "$WORK/run.log" env ROS_IP="$IPA" timeout 400 \
  "$CHECKED" pgmorl_evolution run.launch "${RUN_ARGS[@]}" num_learners:=1 "output_dir:=$WORK/run"
run_pid=${pids[-1]}
wait_for 120 "the warm-up stage finishing" test -f "$WORK/run/checkpoint.bin"
echo "hosts: warm-up done after $((SECONDS - t0)) s; a learner joins from $IPB"
start_bg "$WORK/late.log" ip netns exec "$NS" env ROS_IP="$IPB" \
  roslaunch --screen pgmorl_evolution learners.launch problem:=swimmer_v2 count:=1 prefix:=late
wait_for 120 "the late learner training a task" grep -q "learner: task .* iteration" "$WORK/late.log"
gens_at_kill=$(grep -c "evolution_node: generation" "$WORK/run.log")
echo "hosts: the late learner trains after $((SECONDS - t0)) s (stage $gens_at_kill); killing every process of $NS"
ip netns pids "$NS" | xargs -r kill -KILL
wait "$run_pid"
rc=$?
echo "hosts: the run ended after $((SECONDS - t0)) s, exit $rc"
[[ $rc -eq 0 ]] || fail "the run across hosts failed (exit $rc)"
gens_end=$(grep -c "evolution_node: generation" "$WORK/run.log")
[[ $gens_end -gt $gens_at_kill ]] || fail "no stage finished after the kill ($gens_end stages in all)"
echo "hosts: $((gens_end - gens_at_kill)) of $gens_end stages finished after the kill, on the local learner"

# ---- checks ----
for l in /hostb/learner_0/task /hostb/learner_1/task /late/learner_0/task; do
  grep -q "learner $l joined" "$WORK/run.log" || fail "evolution_node did not report $l joining"
done
grep -q "learner: task .* iteration" "$WORK/hostb.log" || fail "the learners of $IPB trained nothing"
grep -q "rollouts through /hostb/sim_0" "$WORK/hostb.log" || fail "the learners of $IPB did not use their own sim_nodes"
[[ -f $WORK/run/run_summary.txt ]] || fail "the run across hosts wrote no run_summary.txt"
steps=$(summary_value "$WORK/run" env_steps)
budget=$(summary_value "$WORK/run" budget_env_steps)
failed=$(summary_value "$WORK/run" failed_tasks)
echo "hosts: env steps $steps of $budget, failed tasks $failed, lost learners $(summary_value "$WORK/run" lost_learners)"
[[ -n $steps && $steps == "$budget" ]] || fail "env steps $steps, budget $budget"
[[ $failed == 0 ]] || fail "$failed failed tasks"
[[ $steps == "$(summary_value "$WORK/ref" env_steps)" ]] || fail "env steps differ from the reference's"
n=$(find "$WORK/ref/policies" -name '*.policy' | wc -l)
[[ $n -gt 0 ]] || fail "the reference archive is empty"
diff -r "$WORK/ref/policies" "$WORK/run/policies" >"$WORK/diff.log" 2>&1 ||
  fail "the archive differs from the one-host run's ($(wc -l <"$WORK/diff.log") lines of diff -r)"
echo "hosts: PASSED: the archive ($n policies, manifest and policy files) is byte-identical to the one-host run's"
