#!/usr/bin/env bash
# Copies the small text results of finished runs (per run run_summary.txt, curve.csv,
# policies/manifest.csv: the final front with weights, no policy states, and the run's provenance.txt and
# config.yaml where it has them) from an experiment's output root into DEST, in the same layout, and merges
# their rows into DEST/results.csv, so that they can be committed and `scripts/pgmorl_report.py DEST`
# redraws the report from them.
#
# Both tables may have the runner's current header (ending in code_version) or its older one without
# that column; rows of the older header are written with code_version "unknown" (runs made before the
# runner recorded which code made them), and DEST always gets the current header.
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
old_header=problem,algorithm,seed,profile,env_steps,wall_seconds,archive_size,hypervolume,sparsity,expected_utility,cardinality,failed_tasks
header=$old_header,code_version

# normalise TABLE OUT: TABLE's rows (after its header) in the current layout, in OUT; refuses a table of
# another header or a row whose number of fields does not match its header.
normalise() {
  local table=$1 out=$2 first
  first=$(head -n 1 "$table")
  if [[ "$first" == "$header" ]]; then
    awk -F, -v t="$table" 'NR > 1 && NF != 13 { printf "collect_results: %s line %d has %d fields, its header 13; nothing collected\n", t, NR, NF > "/dev/stderr"; bad = 1; exit }
                           NR > 1 { print } END { exit bad }' "$table" > "$out"
  elif [[ "$first" == "$old_header" ]]; then
    awk -F, -v t="$table" 'NR > 1 && NF != 12 { printf "collect_results: %s line %d has %d fields, its header 12; nothing collected\n", t, NR, NF > "/dev/stderr"; bad = 1; exit }
                           NR > 1 { print $0 ",unknown" } END { exit bad }' "$table" > "$out"
  else
    echo "collect_results: $table has another header than the runner's results table; nothing collected" >&2
    return 2
  fi
}

rows=$(mktemp) src=$(mktemp) old=$(mktemp)
trap 'rm -f "$rows" "$src" "$old"' EXIT
normalise "$root/results.csv" "$src" || exit 2
if [[ -f "$dest/results.csv" ]]; then
  normalise "$dest/results.csv" "$old" || exit 2
fi

# The rows to collect: ROOT's rows, filtered to the named runs when there are any.
if [[ $# -eq 0 ]]; then
  cp "$src" "$rows"
else
  for run in "$@"; do
    IFS=/ read -r problem algorithm seed extra <<< "$run"
    if [[ -z "$problem" || -z "$algorithm" || -z "$seed" || -n "$extra" ]]; then
      echo "collect_results: '$run' is not problem/algorithm/seed; nothing collected" >&2
      exit 2
    fi
    row=$(awk -F, -v p="$problem" -v a="$algorithm" -v s="$seed" '$1 == p && $2 == a && $3 == s' "$src")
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
  for f in provenance.txt config.yaml; do  # which code and settings made the run, where the runner wrote them
    if [[ -f "$root/$rel/$f" ]]; then cp "$root/$rel/$f" "$dest/$rel/"; fi
  done
done

# DEST's rows whose key is not collected now, then the collected rows, under one header.
merged="$dest/results.csv.tmp"
{
  printf '%s\n' "$header"
  if [[ -f "$dest/results.csv" ]]; then
    awk -F, 'NR == FNR { key[$1 FS $2 FS $3 FS $4] = 1; next }
             !(($1 FS $2 FS $3 FS $4) in key)' "$rows" "$old"
  fi
  cat "$rows"
} > "$merged"
mv "$merged" "$dest/results.csv"
echo "collect_results: ${#rels[@]} finished runs from $root into $dest ($(($(wc -l < "$dest/results.csv") - 1)) rows there)"
