#!/usr/bin/env bash
# Follows docs/OWN_PROBLEM.md as written: every ```bash block of it, in order, in one shell with a
# fresh HOME (so ~/my_ws is a new workspace) and a master port of its own, then checks what the
# tutorial says the commands produce. Usage: tutorial.sh REPO
set -euo pipefail
REPO=$(cd -P "$1" && pwd)  # physical: the package folder in a workspace is a link
DOC="$REPO/docs/OWN_PROBLEM.md"
WORK=$(mktemp -d /tmp/pgmorl_tutorial_XXXXXX)
trap 'rm -rf "$WORK"' EXIT
mkdir -p "$WORK/home"
# the commands of the tutorial, in order
awk '/^```bash$/{on=1; next} /^```$/{on=0} on' "$DOC" > "$WORK/tutorial_commands.sh"
[[ -s "$WORK/tutorial_commands.sh" ]] || { echo "tutorial.sh: no bash blocks in $DOC"; exit 1; }
echo "tutorial.sh: running $(grep -c . "$WORK/tutorial_commands.sh") command lines of $DOC in $WORK"
export HOME="$WORK/home" PGMORL_REPO="$REPO"
export ROS_MASTER_URI=http://127.0.0.1:$((20000 + RANDOM % 20000)) ROS_HOME="$WORK/ros_home"
(cd "$WORK" && bash -euo pipefail "$WORK/tutorial_commands.sh") > "$WORK/out.txt" 2>&1 || {
  cat "$WORK/out.txt"; echo "tutorial.sh: FAILED: a tutorial command failed (output above)"; exit 1; }
fail=0
check() { if ! grep -qF -- "$1" "$WORK/out.txt"; then echo "tutorial.sh: FAILED: the output lacks '$1'"; fail=1; fi; }
# what the text says the commands print
check "my_robot_problems $HOME/my_ws/src/my_robot_problems/problems.yaml"
check "my-swimmer-sideways-v0 8 2 2 my_robot_problems yaml"
check "my-swimmer-sideways-v0: package my_robot_problems (yaml"
check "1000 random steps"
check "evolution_node: finished in"
check "mean: Sideways Speed="
[[ -s "$HOME/my_runs/sideways/policies/manifest.csv" ]] || { echo "tutorial.sh: FAILED: no manifest"; fail=1; }
[[ -s "$HOME/my_runs/sideways_fast.mp4" ]] || { echo "tutorial.sh: FAILED: no video"; fail=1; }
# the picked policy is the archive's fastest (weight 1,0): its archived speed is the manifest's maximum
best=$(awk -F, 'NR > 1 && ($2 > m || NR == 2) {m = $2} END {printf "%.17g", m}' "$HOME/my_runs/sideways/policies/manifest.csv")
speed=$(sed -n 's/^mean: Sideways Speed=\([^ ]*\) .*/\1/p' "$WORK/out.txt")
python3 -c "import sys; a, b = float(sys.argv[1]), float(sys.argv[2]); sys.exit(0 if a == b else 1)" "$best" "$speed" || {
  echo "tutorial.sh: FAILED: picked policy's speed $speed is not the archive's best $best"; fail=1; }
if [[ $fail -ne 0 ]]; then cat "$WORK/out.txt"; exit 1; fi
echo "tutorial.sh: OK (archive $(($(wc -l < "$HOME/my_runs/sideways/policies/manifest.csv") - 1)) policies, best sideways speed $best)"
