#!/usr/bin/env bash
# rosbag record of the evolution topics into <output_dir>/<bag name>, started once evolution_node
# has validated its parameters and created <output_dir> (so a run refused at start leaves no
# bag behind). Usage: record_front.sh OUTPUT_DIR BAG_NAME [extra rosbag record args]
# (roslaunch appends __name:=... and __log:=..., which rosbag record understands).
set -euo pipefail
dir=$1; bag=$2; shift 2
while [[ ! -d "$dir" ]]; do sleep 0.2; done
exec rosrun rosbag record -O "$dir/$bag" "$@" /pgmorl/pareto_front /pgmorl/population /pgmorl/generation_stats
