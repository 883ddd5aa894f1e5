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
#
# Each run gets a master of its own on a free port, so that two runs started side by side never
# share one: on a shared master their nodes have the same names (the second replaces the first's),
# and the end of the first run takes the master, and so the other run, down with it. A user who
# wants runs on one master points them at it: `-p PORT` among the arguments, or ROS_MASTER_URI set to
# anything but the stock default http://localhost:11311 (which a workspace's setup.bash sets when
# nothing was chosen; hosts across a network always name their master explicitly). The chosen master
# is printed, with the line to export to watch the run (rostopic, rviz).
# Usage: launch_checked.sh PACKAGE FILE.launch [arg:=value ...] [-p PORT]
set -uo pipefail
if [[ $# -lt 2 ]]; then
  echo "usage: $(basename "$0") PACKAGE FILE.launch [arg:=value ...] [-p PORT]" >&2
  exit 2
fi
chosen_port=false
for a in "$@"; do
  [[ "$a" == -p || "$a" == --port || "$a" == --port=* ]] && chosen_port=true
done
if ! $chosen_port && [[ -z "${ROS_MASTER_URI:-}" || "$ROS_MASTER_URI" == http://localhost:11311 ||
  "$ROS_MASTER_URI" == http://localhost:11311/ ]]; then
  # a port the kernel has just handed out and released: free now, and not handed out again soon
  port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])') ||
    { echo "launch_checked: could not find a free port for the run's master" >&2; exit 1; }
  host=${ROS_IP:-${ROS_HOSTNAME:-127.0.0.1}}
  export ROS_MASTER_URI="http://$host:$port"
  set -- "$@" -p "$port"
  echo "launch_checked: this run's master is $ROS_MASTER_URI (to watch it: export ROS_MASTER_URI=$ROS_MASTER_URI)"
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
