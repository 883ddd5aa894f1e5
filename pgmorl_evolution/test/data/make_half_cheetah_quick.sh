#!/usr/bin/env bash
# Regenerates half_cheetah_quick/: five policies of a real quick MO-HalfCheetah-v2 run (seed 0,
# in-process learners), the two ends of its front and three between them, with the run's manifest
# rows and run_summary.txt. The policy_node tests drive robot_sim with them.
# Usage (after scripts/build.sh): pgmorl_evolution/test/data/make_half_cheetah_quick.sh
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/../../../scripts/env.sh"
set +u  # the ROS setup scripts read unset variables
source "$PGMORL_WS/devel/setup.bash"
set -u
run=$(mktemp -d /tmp/pgmorl_hc_quick_XXXXXX)
export ROS_MASTER_URI=http://127.0.0.1:$((20000 + RANDOM % 20000))
"$PGMORL_REPO/pgmorl_evolution/scripts/launch_checked.sh" pgmorl_evolution run.launch problem:=half_cheetah_v2 \
  output_dir:="$run" in_process:=true markers:=false record:=false overwrite:=true -p "${ROS_MASTER_URI##*:}"
out="$here/half_cheetah_quick"
rm -rf "$out" && mkdir -p "$out/policies"
cp "$run/run_summary.txt" "$out/"
/usr/bin/python3 - "$run/policies" "$out/policies" <<'PY'
import csv, shutil, sys
src, dst = sys.argv[1], sys.argv[2]
rows = list(csv.reader(open(src + "/manifest.csv")))
head, body = rows[0], sorted(rows[1:], key=lambda r: float(r[1]))
n = len(body)
keep = [body[round(k * (n - 1) / 4)] for k in range(5)]  # both ends and three evenly between, by speed
with open(dst + "/manifest.csv", "w", newline="") as f:
    w = csv.writer(f, lineterminator="\n")
    w.writerow(head)
    for r in keep:
        w.writerow(r)
        shutil.copy(src + "/" + r[-1], dst + "/" + r[-1])
PY
rm -rf "$run"
echo "wrote $out"
