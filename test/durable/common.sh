# Sourced by the durability tests (full_disk.sh, kill_resume.sh): the ROS environment of the built
# workspace, a work folder removed on exit, a master port of their own, the tiny MO-Hopper-v3 run
# through scripts/run.sh, and killing a whole process tree.
# Usage in a test: source common.sh DEVEL_SETUP_BASH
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
set +u  # catkin's setup files read unset variables
# shellcheck disable=SC1090
source "$1"
set -u
REPO=$(rospack find pgmorl) || fail "rospack cannot find the pgmorl package"
WORK=$(mktemp -d /tmp/pgmorl_durable.XXXXXX)
export ROS_HOME=$WORK/ros_home ROS_LOG_DIR=$WORK/ros_log ROS_IP=127.0.0.1
# a master port no other graph on the machine uses: roslaunch starts this test's own master there
port=$((40000 + $$ % 20000))
while ss -ltn 2>/dev/null | grep -q ":$port "; do port=$((port + 1)); done
export ROS_MASTER_URI=http://127.0.0.1:$port

# The tiny run: MO-Hopper-v3's 15 tasks, warm-up 2 + 6 generations of 2 iterations of 256 x 2 env
# steps (7 stages, 7168 env steps per task), on the shipped graph (2 learners, 2 sim_nodes,
# evolution_node, rosbag record, front_markers).
CFG=$WORK/tiny_hopper_v3.yaml
{
  cat "$REPO/config/hopper_v3.yaml"
  echo "profile_tiny: {env_steps_per_task: 7168, warmup_iterations: 2, update_iterations: 2, steps_per_env: 256, num_envs: 2}"
} >"$CFG"
run_sh() {  # run_sh ARGS...: scripts/run.sh on the built workspace with the tiny run
  PGMORL_SKIP_BUILD=1 "$REPO/scripts/run.sh" profile:=tiny "config:=$CFG" "$@"
}

# Every process of the tree under PID (PID included). roslaunch starts each node in a session of its
# own (setsid), so a process group or session does not reach them; the parent links do.
tree_of() {
  ps -e -o pid=,ppid= | awk -v root="$1" '
    { parent[$1] = $2 }
    END {
      if (!(root in parent)) exit
      keep[root] = 1
      for (grown = 1; grown;) {
        grown = 0
        for (p in parent) if (!(p in keep) && (parent[p] in keep)) { keep[p] = 1; grown = 1 }
      }
      for (p in keep) print p
    }'
}
# SIGKILL the whole tree under PID at once: every process is first stopped (so none can start a
# new one or be restarted by roslaunch while the others die), the tree read again until it no
# longer grows, then all of them are killed. Only descendants of PID (started by this test) are
# touched. Prints how many processes were killed.
kill_tree() {
  local root=$1 all=() seen=" " p grown=1
  while ((grown)); do
    grown=0
    for p in $(tree_of "$root"); do
      [[ $seen == *" $p "* ]] && continue
      kill -STOP "$p" 2>/dev/null
      seen+="$p "
      all+=("$p")
      grown=1
    done
  done
  ((${#all[@]})) && kill -KILL "${all[@]}" 2>/dev/null
  echo "${#all[@]}"
}

started=()
cleanup_common() {
  local p
  for p in "${started[@]}"; do kill_tree "$p" >/dev/null; done
  rm -rf "$WORK"
}
