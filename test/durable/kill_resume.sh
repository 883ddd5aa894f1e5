#!/usr/bin/env bash
# A run killed at any moment resumes to the same result. The tiny MO-Hopper-v3 run (common.sh)
# through scripts/run.sh, as a user starts it, on this test's own master:
#   1. uninterrupted, in ref/: its wall time D; run.sh's last line says the run finished and where,
#      and roslaunch's "REQUIRED process [evolution_node-N] has died!" is not printed;
#   2. in kill/: 3 times, the whole graph (run.sh, launch_checked, roslaunch, its master, learners,
#      sim_nodes, evolution_node, rosbag, front_markers: the process tree this test started) is
#      SIGKILLed at moments drawn uniformly in (0, D) on the run's timeline (seeded:
#      PGMORL_KILL_SEED, default 20261224; the moments are printed). After each kill that left a checkpoint, a plain
#      `scripts/run.sh` into the folder must refuse (exit 2) with the resume:=true and overwrite:=true
#      commands and change nothing; then `run.sh ... resume:=true` continues (a kill before the first
#      checkpoint: a plain run.sh starts afresh);
#   3. the last attempt runs to its end.
# Checked: the final archive of kill/ (every policy file, manifest.csv) and every stage folder are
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

# ---- 2. killed and resumed ----
K=$WORK/kill
RANDOM=$seed
# the kill moments: uniform in (0, D) on the run's own timeline (the time its attempts have run, one
# after another), sorted; as every resume repeats the start-up and the unfinished stage, the
# interrupted run is behind the uninterrupted one at each moment, so every kill lands in the run
moments=$(for ((i = 0; i < kills; ++i)); do
  # 30 random bits scaled to the run's duration
  echo "scale=3; (($RANDOM * 32768 + $RANDOM) + 0.5) / 1073741824 * $D" | bc
done | sort -n)
moments=($moments)
echo "kill_resume: seed $seed, kill moments on the run's timeline (s): ${moments[*]}"
fingerprint() { (cd "$K" && find . -type f -printf '%p %s %T@\n' | sort); }
attempt=0
start_attempt() {  # start_attempt LOG: run.sh into kill/, resuming when an unfinished run is there
  local args=("output_dir:=$K")
  if [[ -f $K/checkpoint.bin ]]; then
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
timeline=0  # seconds the attempts have run so far
refusals=0
killed=0
for ((i = 0; i < kills; ++i)); do
  log=$WORK/attempt_$attempt.log
  start_attempt "$log"
  t_start=$(date +%s.%N)
  deadline=$(echo "$t_start + ${moments[i]} - $timeline" | bc)
  while kill -0 "$pid" 2>/dev/null && (($(echo "$(date +%s.%N) < $deadline" | bc))); do sleep 0.05; done
  ran=$(echo "$(date +%s.%N) - $t_start" | bc)
  timeline=$(echo "$timeline + $ran" | bc)
  if ! kill -0 "$pid" 2>/dev/null; then
    wait "$pid"
    echo "kill_resume: attempt $attempt ended by itself (exit $?) before the moment ${moments[i]} s; no more kills"
    break
  fi
  n=$(kill_tree "$pid")
  wait "$pid" 2>/dev/null
  killed=$((killed + 1))
  printf 'kill_resume: attempt %d: SIGKILLed %d processes %.2f s after its start (timeline %.2f s; %d stage(s) logged in this attempt; checkpoint %s)\n' \
    "$attempt" "$n" "$ran" "$timeline" "$(grep -c "evolution_node: generation" "$log")" \
    "$([[ -f $K/checkpoint.bin ]] && echo present || echo absent)"
  attempt=$((attempt + 1))
done
((killed == kills)) || fail "only $killed of $kills kills landed in the run"

# ---- 3. to the end ----
log=$WORK/attempt_$attempt.log
start_attempt "$log"
wait "$pid"
rc=$?
[[ $rc -eq 0 ]] || fail "the last attempt failed (exit $rc)"
check_last_line "$log" "$K"
echo "kill_resume: attempt $attempt ran to its end; $refusals plain run.sh refused to replace the unfinished run"

# ---- checks ----
[[ -f $K/run_summary.txt ]] || fail "the resumed run wrote no run_summary.txt"
diff -r "$WORK/ref/policies" "$K/policies" >"$WORK/diff.log" 2>&1 ||
  fail "the archive differs from the uninterrupted run's: $(head -n 5 "$WORK/diff.log")"
stages_ref=$(cd "$WORK/ref" && find . -maxdepth 1 -regex '\./[0-9]+' | sort)
stages_k=$(cd "$K" && find . -maxdepth 1 -regex '\./[0-9]+' | sort)
[[ $stages_ref == "$stages_k" ]] || fail "stage folders differ: ref $(echo $stages_ref), resumed $(echo $stages_k)"
for s in $stages_ref; do
  diff -r "$WORK/ref/$s" "$K/$s" >"$WORK/diff.log" 2>&1 ||
    fail "stage folder $s differs from the uninterrupted run's: $(head -n 5 "$WORK/diff.log")"
done
diff <(grep -v '^wall_seconds ' "$WORK/ref/run_summary.txt") <(grep -v '^wall_seconds ' "$K/run_summary.txt") \
  >"$WORK/diff.log" || fail "run_summary.txt differs beyond the wall time: $(cat "$WORK/diff.log")"
echo "kill_resume: PASSED: after $kills kills the archive ($n_ref policies + manifest), the $(echo "$stages_ref" | wc -w)" \
  "stage folders and run_summary.txt (but its wall time) are byte-identical to the uninterrupted run's"
