#!/usr/bin/env bash
# Whole-run speed: runs one problem with the paper's training shape (its config's paper profile:
# tasks, envs, rollout length, PPO settings) and then measures, in the same invocation, this
# machine's physics limit on policies from the run's own archive (bench_run_speed), printing the
# run's env steps/s against it and the breakdown of the learners' time (timing.csv).
#
# usage: scripts/bench_run_speed.sh PROBLEM [--warmup N --update N --generations G] [roslaunch args...]
#   PROBLEM        config name, e.g. hopper_v3, humanoid_v2
#   --warmup N     warm-up iterations; --update N: iterations per generation; --generations G: how many.
#                  Given together, they shorten the run (the budget becomes (N_w + G N_u) iterations per
#                  task) without changing what one iteration does; left out, the full paper run.
#   roslaunch args e.g. num_learners:=2 seed:=1
# Output: $PGMORL_SPEED_OUT (default /tmp/pgmorl_speed/PROBLEM) holds the run; the figures go to stdout.
# Do not time anything else on the machine meanwhile: the limit and the run share its cores.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
[[ $# -ge 1 ]] || { echo "usage: $0 PROBLEM [--warmup N --update N --generations G] [roslaunch args...]" >&2; exit 2; }
problem=$1; shift
config="$PGMORL_REPO/config/$problem.yaml"
[[ -f "$config" ]] || { echo "bench_run_speed.sh: no config $config (problems: $(cd "$PGMORL_REPO/config" && ls -- *_v*.yaml | sed 's/\.yaml$//' | tr '\n' ' '))" >&2; exit 2; }
warmup="" update="" gens=""
args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --warmup|--update|--generations)
      [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]{0,4}$ ]] || { echo "bench_run_speed.sh: $1 needs a positive integer" >&2; exit 2; }
      case "$1" in --warmup) warmup=$2;; --update) update=$2;; --generations) gens=$2;; esac
      shift 2;;
    *) args+=("$1"); shift;;
  esac
done
out="${PGMORL_SPEED_OUT:-/tmp/pgmorl_speed/$problem}"
mkdir -p "$out"
if [[ -n "$warmup$update$gens" ]]; then
  [[ -n "$warmup" && -n "$update" && -n "$gens" ]] || { echo "bench_run_speed.sh: give --warmup, --update and --generations together" >&2; exit 2; }
  # the same config with a shorter paper budget: rewrite the three keys of the profile_paper block only
  steps=$(awk '/^learner:/{l=1;next} /^[^ #]/{l=0} l && $1=="steps_per_env:"{print $2}' "$config")
  envs=$(awk '/^learner:/{l=1;next} /^[^ #]/{l=0} l && $1=="num_envs:"{print $2}' "$config")
  budget=$(( (warmup + gens * update) * steps * envs ))
  short="$out.yaml"
  awk -v b="$budget" -v w="$warmup" -v u="$update" '
    /^profile_paper:/ {p=1; print; next}
    /^[^ #]/ {p=0}
    p && $1=="env_steps_per_task:" {print "  env_steps_per_task: " b; next}
    p && $1=="warmup_iterations:" {print "  warmup_iterations: " w; next}
    p && $1=="update_iterations:" {print "  update_iterations: " u; next}
    {print}' "$config" > "$short"
  config="$short"
  echo "bench_run_speed.sh: $problem, warm-up $warmup + $gens generations of $update iterations of $envs x $steps env steps per task ($config)"
fi
[[ "${PGMORL_SKIP_BUILD:-0}" == 1 ]] || "$PGMORL_REPO/scripts/build.sh"
set +u
source "$PGMORL_WS/devel/setup.bash"
set -u
# a master of its own, so that a run elsewhere on this machine is not joined
export ROS_MASTER_URI="http://localhost:${PGMORL_SPEED_PORT:-11611}"
t0=$(date +%s.%N)
"$PGMORL_REPO/pgmorl_evolution/scripts/launch_checked.sh" pgmorl_evolution run.launch problem:="$problem" \
  profile:=paper config:="$config" output_dir:="$out" record:=false markers:=false overwrite:=true \
  ${args[@]+"${args[@]}"} > "$out.launch.log" 2>&1 || { echo "bench_run_speed.sh: the run failed; see $out.launch.log" >&2; tail -20 "$out.launch.log" >&2; exit 1; }
t1=$(date +%s.%N)
echo "bench_run_speed.sh: roslaunch start to exit $(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.1f", b - a}') s"
exec "$PGMORL_WS/devel/lib/pgmorl_evolution/bench_run_speed" "$out" --config "$config"
