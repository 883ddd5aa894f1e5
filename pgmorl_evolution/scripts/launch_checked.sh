#!/usr/bin/env bash
# roslaunch with an honest exit status. roslaunch itself exits 0 when a node dies, even the
# required evolution_node, so a script (run.sh, CI, a user's batch job) cannot tell a refused or
# crashed run from a finished one. This wrapper runs `roslaunch "$@"`, shows its output as usual,
# keeps a copy, and exits
#   1  when evolution_node (or meta_node, for algorithm:=meta) exited with a non-zero status or was killed by a signal (bad parameters,
#      a bad checkpoint, a failed task, a crash),
#   roslaunch's own status otherwise (e.g. 1 for an unknown launch file or bad launch args).
# Ctrl-C stops the run as with plain roslaunch (roslaunch shuts the nodes down itself, which it does
# not report as a death; the last checkpoint lets `resume:=true` continue).
# Usage: launch_checked.sh PACKAGE FILE.launch [arg:=value ...]
set -uo pipefail
if [[ $# -lt 2 ]]; then
  echo "usage: $(basename "$0") PACKAGE FILE.launch [arg:=value ...]" >&2
  exit 2
fi
log=$(mktemp "${TMPDIR:-/tmp}/pgmorl_launch.XXXXXX.log")
trap 'rm -f "$log"' EXIT
# tee -i: Ctrl-C reaches roslaunch (which shuts the graph down and prints its last lines) but not tee
roslaunch "$@" 2>&1 | tee -i "$log"
rc=${PIPESTATUS[0]}
# roslaunch describes a node's non-zero exit as "process has died [pid P, exit code C, cmd <binary> ...]",
# after "[evolution_node-N]" or, for a required node as in run.launch, after "REQUIRED process
# [evolution_node-N] has died!" (which it also prints when the node finished cleanly, exit code 0). So the
# test is the description with evolution_node's binary; colour codes are removed first.
died=$(sed 's/\x1b\[[0-9;]*m//g' "$log" |
  grep -oE 'process has died \[pid [0-9]+, exit code -?[0-9]+, cmd [^ ]*/(evolution|meta)_node' | head -n 1)
if [[ -n "$died" ]]; then
  code=$(sed -E 's/.*exit code (-?[0-9]+).*/\1/' <<<"$died")
  echo "launch_checked: ${died##*/} failed (exit code $code; a negative code is the signal that killed it);" \
    "its error message is above ([FATAL] / [ERROR] lines)" >&2
  exit 1
fi
if [[ $rc -ne 0 ]]; then
  echo "launch_checked: roslaunch $* exited with status $rc" >&2
fi
exit "$rc"
