# Shared by the graph test scripts (two_runs.sh, params_per_run.sh, master_gone.sh), sourced after
# `set -uo pipefail`: fail, kill_tree, the workspace's environment, and a tiny MO-Swimmer-v2 config.

fail() {
  echo "FAILED: $*"
  exit 1
}

# roslaunch starts every node in a session of its own (setsid), so neither a process group nor a
# session reaches a whole run: kill_tree freezes a process and all its descendants, then signals them
descendants() {
  local c
  for c in $(ps -o pid= --ppid "$1" 2>/dev/null); do
    echo "$c"
    descendants "$c"
  done
}
kill_tree() {  # kill_tree SIGNAL PID
  local all
  all="$2 $(descendants "$2")"
  [[ $1 == KILL ]] && kill -STOP $all 2>/dev/null
  kill "-$1" $all 2>/dev/null
}

# source_workspace SCRIPT_NAME DEVEL_SETUP_BASH: checks the argument and sources the workspace
source_workspace() {
  [[ -f "$2" ]] || { echo "usage: $1 DEVEL_SETUP_BASH"; exit 2; }
  export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
  set +u  # catkin's setup files read unset variables
  # shellcheck disable=SC1090
  source "$2"
  set -u
}

# tiny_config FILE PROFILE: MO-Swimmer-v2's config with a profile of 22 iterations of 1024 x 2 env
# steps per task (warm-up 2, 10 generations of 2), about a minute and a half with one learner
tiny_config() {
  {
    cat "$(rospack find pgmorl)/config/swimmer_v2.yaml"
    echo "profile_$2: {env_steps_per_task: 45056, warmup_iterations: 2, update_iterations: 2, steps_per_env: 1024, num_envs: 2}"
  } >"$1"
}
