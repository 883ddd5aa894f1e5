#!/usr/bin/env bash
# Copies the small text results of finished runs (results.csv, and per run run_summary.txt, curve.csv and
# policies/manifest.csv: the final front with weights, no policy states) from an experiment's output root
# into DEST, in the same layout, so that they can be committed and `scripts/pgmorl_report.py DEST` redraws
# the report from them. Usage: scripts/collect_results.sh ROOT DEST
set -euo pipefail
[[ $# -eq 2 ]] || { echo "usage: scripts/collect_results.sh ROOT DEST" >&2; exit 2; }
root=$1 dest=$2
[[ -f "$root/results.csv" ]] || { echo "collect_results: $root/results.csv: no results table" >&2; exit 2; }
mkdir -p "$dest"
cp "$root/results.csv" "$dest/results.csv"
n=0
while IFS= read -r summary; do
  run=$(dirname "$summary")
  rel=${run#"$root"/}
  mkdir -p "$dest/$rel/policies"
  cp "$summary" "$dest/$rel/"
  [[ -f "$run/curve.csv" ]] && cp "$run/curve.csv" "$dest/$rel/"
  cp "$run/policies/manifest.csv" "$dest/$rel/policies/"
  n=$((n + 1))
done < <(find "$root" -mindepth 4 -maxdepth 4 -name run_summary.txt | sort)
echo "collect_results: $n finished runs from $root into $dest"
