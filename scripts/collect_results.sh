#!/usr/bin/env bash
# Copies the small text results of finished runs (per run run_summary.txt, curve.csv and
# policies/manifest.csv: the final front with weights, no policy states) from an experiment's output root
# into DEST, in the same layout, and merges their rows into DEST/results.csv, so that they can be committed
# and `scripts/pgmorl_report.py DEST` redraws the report from them.
#
# DEST's table is merged, not replaced: its rows are kept unless ROOT has a row of the same problem,
# algorithm, seed and profile (then ROOT's replaces it), so results gathered on several machines, each
# with its own output root, add up in one committed folder. With RUN arguments (problem/algorithm/seed,
# e.g. hopper_v3/pgmorl/2) only those runs are collected; every one must have finished in ROOT.
# Usage: scripts/collect_results.sh ROOT DEST [RUN...]
# Exit status: 0 collected, 2 bad arguments (nothing in DEST is changed).
set -euo pipefail
[[ $# -ge 2 ]] || { echo "usage: scripts/collect_results.sh ROOT DEST [problem/algorithm/seed ...]" >&2; exit 2; }
root=${1%/} dest=${2%/}
shift 2
[[ -f "$root/results.csv" ]] || { echo "collect_results: $root/results.csv: no results table" >&2; exit 2; }
header=$(head -n 1 "$root/results.csv")
if [[ -f "$dest/results.csv" && "$(head -n 1 "$dest/results.csv")" != "$header" ]]; then
  echo "collect_results: $dest/results.csv has another header than $root/results.csv; nothing collected" >&2
  exit 2
fi

# The rows to collect: ROOT's rows (after its header), filtered to the named runs when there are any.
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
if [[ $# -eq 0 ]]; then
  tail -n +2 "$root/results.csv" > "$rows"
else
  for run in "$@"; do
    IFS=/ read -r problem algorithm seed extra <<< "$run"
    if [[ -z "$problem" || -z "$algorithm" || -z "$seed" || -n "$extra" ]]; then
      echo "collect_results: '$run' is not problem/algorithm/seed; nothing collected" >&2
      exit 2
    fi
    row=$(awk -F, -v p="$problem" -v a="$algorithm" -v s="$seed" 'NR > 1 && $1 == p && $2 == a && $3 == s' \
          "$root/results.csv")
    if [[ -z "$row" ]]; then
      echo "collect_results: $run has no row in $root/results.csv (not finished there); nothing collected" >&2
      exit 2
    fi
    printf '%s\n' "$row" >> "$rows"
  done
fi

# Every collected row's run folder (the runner's layout) must hold its files before anything is copied.
rels=()
while IFS=, read -r problem algorithm seed profile _; do
  rel="${problem}_${profile}/$algorithm/$seed"
  for f in run_summary.txt policies/manifest.csv; do
    [[ -f "$root/$rel/$f" ]] || { echo "collect_results: $root/$rel/$f is missing; nothing collected" >&2; exit 2; }
  done
  rels+=("$rel")
done < "$rows"

mkdir -p "$dest"
for rel in "${rels[@]}"; do
  mkdir -p "$dest/$rel/policies"
  cp "$root/$rel/run_summary.txt" "$dest/$rel/"
  [[ -f "$root/$rel/curve.csv" ]] && cp "$root/$rel/curve.csv" "$dest/$rel/"
  cp "$root/$rel/policies/manifest.csv" "$dest/$rel/policies/"
done

# DEST's rows whose key is not collected now, then the collected rows, under one header.
merged="$dest/results.csv.tmp"
{
  printf '%s\n' "$header"
  if [[ -f "$dest/results.csv" ]]; then
    awk -F, 'NR == FNR { key[$1 FS $2 FS $3 FS $4] = 1; next }
             FNR > 1 && !(($1 FS $2 FS $3 FS $4) in key)' "$rows" "$dest/results.csv"
  fi
  cat "$rows"
} > "$merged"
mv "$merged" "$dest/results.csv"
echo "collect_results: ${#rels[@]} finished runs from $root into $dest ($(($(wc -l < "$dest/results.csv") - 1)) rows there)"
