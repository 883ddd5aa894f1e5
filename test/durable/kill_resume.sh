#!/usr/bin/env bash
# A run killed at any moment resumes to the same result. The tiny MO-Hopper-v3 run (common.sh)
# through scripts/run.sh, as a user starts it, on this test's own master:
#   1. uninterrupted, in ref/: its wall time D; run.sh's last line says the run finished and where,
#      and roslaunch's "REQUIRED process [evolution_node-N] has died!" is not printed;
#   2. in kill_0/: 3 times, the whole graph (run.sh, launch_checked, roslaunch, its master, learners,
#      sim_nodes, evolution_node, rosbag, front_markers: the process tree this test started) is
#      SIGKILLed at a moment drawn uniformly over the attempt's expected duration (seeded:
#      PGMORL_KILL_SEED, default 20261224; fractions and seconds are printed). After each kill that
#      left a checkpoint, a plain `scripts/run.sh` into the folder must refuse (exit 2) with the
#      resume:=true and overwrite:=true commands and change nothing; then `run.sh ... resume:=true`
#      continues (after a kill before the first checkpoint a plain run.sh starts afresh);
#   3. the last attempt runs to its end.
# Checked: the final archive of kill_0/ (every policy file, manifest.csv) and every stage folder are
# byte-identical to ref/'s (diff -r, so a stale temporary would fail too), run_summary.txt agrees
# except for the wall time, and every attempt's run.sh ends with its own last line.
set -uo pipefail
# shellcheck source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  if [[ $rc -ne 0 && $rc -ne $SKIP ]]; then
    for f in "$WORK"/*.log; do
      [[ -f $f ]] || continue
      echo "----- last lines of $(basename "$f")"
      tail -n 25 "$f"
    done
  fi
  cleanup_common
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

seed=${PGMORL_KILL_SEED:-20261224}
kills=3
last_line() { grep -v '^\s*$' "$1" | tail -n 1; }
check_last_line() {  # check_last_line LOG: run.sh's own line ends the log, roslaunch's red line is gone
  grep -q 'REQUIRED process \[evolution_node-[0-9]*\] has died' "$1" &&
    fail "$(basename "$1"): roslaunch's 'REQUIRED process ... has died!' line was printed"
  [[ $(last_line "$1") == "run.sh: the run finished; results in $2 "* ]] ||
    fail "$(basename "$1") does not end with run.sh's 'the run finished' line: $(last_line "$1")"
}

# ---- 1. uninterrupted ----
t0=$(date +%s.%N)
run_sh "output_dir:=$WORK/ref" >"$WORK/ref.log" 2>&1 || fail "the uninterrupted run failed (exit $?)"
D=$(echo "$(date +%s.%N) - $t0" | bc)
[[ -f $WORK/ref/run_summary.txt ]] || fail "the uninterrupted run wrote no run_summary.txt"
check_last_line "$WORK/ref.log" "$WORK/ref"
n_ref=$(find "$WORK/ref/policies" -name '*.policy' | wc -l)
((n_ref > 0)) || fail "the uninterrupted run archived no policy"
printf 'kill_resume: uninterrupted run: %.1f s, %d archived policies, %d stages\n' "$D" "$n_ref" \
  "$(find "$WORK/ref" -maxdepth 1 -regex '.*/[0-9]+' | wc -l)"

# when the uninterrupted run's node started and finished each stage (s after run.sh started), from
# the stamps of its log lines (ROS wall time)
stamp_of() { sed 's/\x1b\[[0-9;]*m//g' "$1" | grep -m 1 -E "$2" | sed -E 's/^\[ INFO\] \[([0-9.]+)\].*/\1/'; }
S=$(echo "$(stamp_of "$WORK/ref.log" 'evolution_node: MO-Hopper-v3, ') - $t0" | bc)
T=()
for ((k = 0; ; ++k)); do
  st=$(stamp_of "$WORK/ref.log" "evolution_node: generation $k/")
  [[ -n $st ]] || break
  T+=("$(echo "$st - $t0" | bc)")
done
((${#T[@]} > 1)) || fail "no generation lines with stamps in the uninterrupted run's log"
printf 'kill_resume: start-up %.1f s; stages ended at %s s\n' "$S" "$(printf '%.1f ' "${T[@]}")"

# ---- 2. killed and resumed ----
# Each kill's moment is uniform over the attempt's expected duration: the whole run for a fresh
# start, the start-up plus the uninterrupted run's time after the checkpointed stage for a resume
# (seeded fractions, printed with the seconds). Should an attempt still end before its moment (the
# machine got faster), that folder's run is checked like the others and the remaining kills go to a
# fresh folder, so that all kills land in a run.
RANDOM=$seed
fingerprint() { (cd "$K" && find . -type f -printf '%p %s %T@\n' | sort); }
attempt=0
start_attempt() {  # start_attempt LOG: run.sh into $K, resuming when an unfinished run is there
  local args=("output_dir:=$K")
  if [[ -f $K/checkpoint.bin && ! -f $K/run_summary.txt ]]; then
    # the rule of run.sh: a plain run into a folder with an unfinished run changes nothing
    local before after rc
    before=$(fingerprint)
    run_sh "output_dir:=$K" >"$WORK/refused_$attempt.log" 2>&1
    rc=$?
    after=$(fingerprint)
    [[ $rc -eq 2 ]] || fail "a plain run.sh into a folder with a checkpoint exited $rc, not 2"
    grep -q "run.sh .*output_dir:=$K resume:=true" "$WORK/refused_$attempt.log" &&
      grep -q "run.sh .*output_dir:=$K overwrite:=true" "$WORK/refused_$attempt.log" ||
      fail "the refusal does not say how to resume and how to start over: $(cat "$WORK/refused_$attempt.log")"
    [[ $before == "$after" ]] || fail "the refused run.sh changed the folder"
    refusals=$((refusals + 1))
    args+=("resume:=true")
  fi
  echo "kill_resume: attempt $attempt: run.sh ${args[*]}"
  setsid -w env PGMORL_SKIP_BUILD=1 "$REPO/scripts/run.sh" profile:=tiny "config:=$CFG" "${args[@]}" >"$1" 2>&1 &
  pid=$!
  started+=("$pid")
}
# the last stage this folder's attempts logged (its checkpoint is written before the line), -1: none
last_stage() { cat "$WORK"/attempt_*_"$folder".log 2>/dev/null | grep -oE 'evolution_node: generation [0-9]+/' |
  grep -oE '[0-9]+' | sort -n | tail -n 1; }
stage_stats() { grep -c "evolution_node: generation" "$1"; }
check_folder() {  # check_folder DIR: the finished run in DIR is byte-identical to ref/
  local s
  [[ -f $1/run_summary.txt ]] || fail "$1: the resumed run wrote no run_summary.txt"
  diff -r "$WORK/ref/policies" "$1/policies" >"$WORK/diff.log" 2>&1 ||
    fail "$1: the archive differs from the uninterrupted run's: $(head -n 5 "$WORK/diff.log")"
  stages_ref=$(cd "$WORK/ref" && find . -maxdepth 1 -regex '\./[0-9]+' | sort)
  local stages_k
  stages_k=$(cd "$1" && find . -maxdepth 1 -regex '\./[0-9]+' | sort)
  [[ $stages_ref == "$stages_k" ]] || fail "$1: stage folders differ: ref $(echo $stages_ref), resumed $(echo $stages_k)"
  for s in $stages_ref; do
    diff -r "$WORK/ref/$s" "$1/$s" >"$WORK/diff.log" 2>&1 ||
      fail "$1: stage folder $s differs from the uninterrupted run's: $(head -n 5 "$WORK/diff.log")"
  done
  diff <(grep -v '^wall_seconds ' "$WORK/ref/run_summary.txt") <(grep -v '^wall_seconds ' "$1/run_summary.txt") \
    >"$WORK/diff.log" || fail "$1: run_summary.txt differs beyond the wall time: $(cat "$WORK/diff.log")"
  folders_checked=$((folders_checked + 1))
}
refusals=0
killed=0
folder=0
folders_checked=0
K=$WORK/kill_$folder
while ((killed < kills)); do
  log=$WORK/attempt_${attempt}_$folder.log
  k=$(last_stage)
  if [[ -z $k ]]; then expected=$D; else expected=$(echo "$S + $D - ${T[k]:-$D}" | bc); fi
  fraction=$(echo "scale=6; (($RANDOM * 32768 + $RANDOM) + 0.5) / 1073741824" | bc)
  moment=$(echo "$fraction * $expected" | bc)
  start_attempt "$log"
  t_start=$(date +%s.%N)
  deadline=$(echo "$t_start + $moment" | bc)
  while kill -0 "$pid" 2>/dev/null && (($(echo "$(date +%s.%N) < $deadline" | bc))); do sleep 0.05; done
  ran=$(echo "$(date +%s.%N) - $t_start" | bc)
  if ! kill -0 "$pid" 2>/dev/null; then
    wait "$pid"
    rc=$?
    printf 'kill_resume: attempt %d ended by itself (exit %d) before its moment %.2f s; the next kill goes to a fresh folder\n' \
      "$attempt" "$rc" "$moment"
    [[ $rc -eq 0 ]] || fail "attempt $attempt failed (exit $rc)"
    check_last_line "$log" "$K"
    check_folder "$K"
    folder=$((folder + 1))
    K=$WORK/kill_$folder
  else
    n=$(kill_tree "$pid")
    wait "$pid" 2>/dev/null
    killed=$((killed + 1))
    printf 'kill_resume: attempt %d: SIGKILLed %d processes at %.2f s = %.3f of its expected %.1f s (%d stage(s) logged in this attempt; checkpoint %s)\n' \
      "$attempt" "$n" "$ran" "$fraction" "$expected" "$(stage_stats "$log")" \
      "$([[ -f $K/checkpoint.bin ]] && echo present || echo absent)"
    if [[ -f $K/run_summary.txt ]]; then
      # killed while it shut down after its end: that run is finished; the next kill needs a new one
      echo "kill_resume: the run in $(basename "$K") had finished (run_summary.txt); the next attempt goes to a fresh folder"
      check_folder "$K"
      folder=$((folder + 1))
      K=$WORK/kill_$folder
    fi
  fi
  attempt=$((attempt + 1))
done

# ---- 3. to the end ----
log=$WORK/attempt_${attempt}_$folder.log
start_attempt "$log"
wait "$pid"
rc=$?
[[ $rc -eq 0 ]] || fail "the last attempt failed (exit $rc)"
check_last_line "$log" "$K"
echo "kill_resume: attempt $attempt ran to its end; $refusals plain run.sh refused to replace the unfinished run"

# ---- checks ----
check_folder "$K"
echo "kill_resume: PASSED: after $kills kills the archive ($n_ref policies + manifest), the $(echo "$stages_ref" | wc -w)" \
  "stage folders and run_summary.txt (but its wall time) of $folders_checked resumed run(s) are byte-identical to the" \
  "uninterrupted run's"
