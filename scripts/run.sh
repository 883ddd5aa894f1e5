#!/usr/bin/env bash
# The main job: installs, builds, then runs PGMORL on MO-Hopper-v3 with the quick profile
# (`roslaunch pgmorl_evolution hopper_v3.launch`; 15 tasks on 2 learners, 100 iterations of 2048 env
# steps per task). Extra arguments go to roslaunch, e.g. `scripts/run.sh profile:=paper seed:=1`.
# Output (reference text layout per stage, archive policies + manifest, front.bag):
# ~/pgmorl_runs/hopper_v3_<profile>/<algorithm>/<seed>/ unless output_dir:=... is given.
# The run folder decides what a plain `scripts/run.sh` does there:
#   empty or new          the run starts;
#   a finished run        (run_summary.txt) it is replaced by a fresh run;
#   an unfinished run     (a checkpoint but no run_summary.txt: the run was stopped or killed) nothing
#                         is started or changed: the script says how to continue it (resume:=true) or
#                         to start over (overwrite:=true) and exits 2;
#   in use                (another run holds its lock) refused, exit 2.
# resume:=... or overwrite:=... on the command line go to the launch file unchanged.
# Exit status: 0 for a finished run (the last line says where its results are), 1 when evolution_node
# refused its arguments or failed (the last lines say how to resume when a checkpoint is there), 2 for
# a folder refused as above.
set -euo pipefail
if [[ " $* " == *" --help "* || " $* " == *" -h "* ]]; then
  # this header is the usage
  sed -n '2,/^set -euo pipefail/p' "${BASH_SOURCE[0]}" | sed '$d' | sed -E 's/^# ?//'
  exit 0
fi
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"

# the run folder, as run.launch computes it
arg_value() {  # arg_value NAME DEFAULT: the value of NAME:=... in the arguments (the last one wins)
  local v=$2 a
  for a in "${args[@]}"; do [[ $a == "$1:="* ]] && v=${a#"$1:="}; done
  printf '%s' "$v"
}
args=("$@")
profile=$(arg_value profile quick)
algorithm=$(arg_value algorithm pgmorl)
out=$(arg_value output_dir "$HOME/pgmorl_runs/hopper_v3_$profile/$algorithm/$(arg_value seed 0)")
# the commands this script suggests: these arguments without resume:=/overwrite:=, plus one of them
shown=""
for a in "${args[@]}"; do [[ $a == resume:=* || $a == overwrite:=* ]] || shown+=" $(printf "%q" "$a")"; done
resume_cmd="scripts/run.sh$shown resume:=true"
overwrite_cmd="scripts/run.sh$shown overwrite:=true"

has_checkpoint() { [[ -f $out/checkpoint.bin || -d $out/meta_checkpoint ]]; }
if [[ " $* " != *" resume:="* && " $* " != *" overwrite:="* ]]; then
  if [[ -f $out/.lock ]] && ! flock -n "$out/.lock" true 2>/dev/null; then
    echo "run.sh: $out is in use by another run (pid $(head -c 32 "$out/.lock" | tr -d '\n')); nothing was started." >&2
    echo "run.sh: wait for it to end, or choose another folder with output_dir:=DIR" >&2
    exit 2
  fi
  if has_checkpoint && [[ ! -f $out/run_summary.txt ]]; then
    {
      echo "run.sh: $out holds an unfinished run (a checkpoint, no run_summary.txt): it was stopped or killed."
      echo "run.sh: nothing was started or changed. To continue it from its last checkpoint:"
      echo "    $resume_cmd"
      echo "run.sh: to throw it away and start over:"
      echo "    $overwrite_cmd"
      echo "run.sh: (or choose another folder with output_dir:=DIR)"
    } >&2
    exit 2
  fi
  # a finished run there (or only stage files of a run killed before its first checkpoint) is
  # replaced: a rerun of the main job is a new run (evolution_node alone refuses that without overwrite:=true)
  if [[ -f $out/run_summary.txt ]]; then
    echo "run.sh: $out holds a finished run; it is replaced by this one (output_dir:=DIR keeps it)"
  fi
  args+=("overwrite:=true")
fi

# PGMORL_SKIP_BUILD=1: use the workspace as it is (tests run this script against the built tree)
[[ "${PGMORL_SKIP_BUILD:-0}" == 1 ]] || "$PGMORL_REPO/scripts/build.sh"
set +u  # the catkin/ROS setup scripts read unset variables
source "$PGMORL_WS/devel/setup.bash"
set -u

# launch_checked.sh: roslaunch, but exit status 1 when evolution_node fails (roslaunch alone says 0).
# evolution_node is required="true" and exits when the run is done, so roslaunch's last words even for
# a finished run are a red "REQUIRED process [evolution_node-N] has died!": that one line is left out
# (launch_checked.sh reports a real failure itself) and the script ends with its own line instead.
# The filter ignores Ctrl-C, as tee does in launch_checked.sh, so that roslaunch's shutdown lines
# still get through; the script itself waits for roslaunch and then says how to resume.
interrupted=0
trap 'interrupted=1' INT
set +e
"$PGMORL_REPO/pgmorl_evolution/scripts/launch_checked.sh" pgmorl_evolution hopper_v3.launch "${args[@]}" |
  (trap '' INT; exec grep --line-buffered -v -E 'REQUIRED process \[(evolution|meta)_node-[0-9]+\] has died!')
rc=${PIPESTATUS[0]}
set -e
trap - INT
if [[ $rc -eq 0 && $interrupted -eq 0 && -f $out/run_summary.txt ]]; then
  echo "run.sh: the run finished; results in $out (run_summary.txt, policies/ with manifest.csv, per-stage folders, front.bag)"
  exit 0
fi
[[ $interrupted -eq 0 ]] || rc=130
[[ $rc -ne 0 ]] || rc=1
if has_checkpoint; then
  echo "run.sh: the run did not finish (exit $rc); its last checkpoint is in $out. Continue it with:" >&2
  echo "    $resume_cmd" >&2
else
  echo "run.sh: the run did not finish (exit $rc); no checkpoint was written in $out (see the messages above)" >&2
fi
exit "$rc"
