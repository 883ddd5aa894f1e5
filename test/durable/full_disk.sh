#!/usr/bin/env bash
# A run on a full disk ends with an error naming the file and leaves nothing half written. The tiny
# MO-Hopper-v3 run (common.sh) through scripts/run.sh, its output_dir a tmpfs too small for it:
#   A. 256 KB: the disk fills at the first checkpoint;
#   B. 1.5 checkpoints (sizes from a run on the ordinary disk): the first checkpoint fits, the next
#      one, which needs room for the old and the new copy, does not; then the tmpfs grows and
#      `run.sh resume:=true` continues from the checkpoint that survived;
#   C. a finished run's folder without policies/ and run_summary.txt, on a disk with room for half
#      the archive: `run.sh resume:=true` (only the archive is left to write) fills it in policies/;
#      then the tmpfs grows and a second resume finishes.
# Checked each time: run.sh exits 1 and ends with its own "did not finish" line; evolution_node's
# message names a file in the run folder and "No space left on device"; no run_summary.txt; no
# temporary left; every file there is complete: each *.policy loads (pgmorl_export), a checkpoint
# loads and replays (pgmorl_history), each csv / txt file ends with a newline and each row of a csv
# has its header's field count, each front file's fields are numbers. In C also: policy files were
# written before the failure and load, and there is no manifest.csv. After B's and C's resumes the
# archive (policy files and manifest) is byte-identical to the run on the ordinary disk.
# The tmpfs lives in a mount namespace of this script alone (unshare), so it disappears with the
# script whatever happens, and is unmounted on every exit (trap). Exit 77 (ctest: skipped), with a
# message, where a tmpfs cannot be mounted (not root, no CAP_SYS_ADMIN, no unshare).
set -uo pipefail
if [[ -z "${PGMORL_FULL_DISK_NS:-}" ]]; then
  if [[ $(id -u) -ne 0 ]]; then
    echo "SKIPPED: not root: a tmpfs cannot be mounted for the full-disk test"
    exit 77
  fi
  if ! unshare --mount --propagation private true 2>/dev/null; then
    echo "SKIPPED: 'unshare --mount' failed (no CAP_SYS_ADMIN?): a private tmpfs cannot be mounted here"
    exit 77
  fi
  PGMORL_FULL_DISK_NS=1 exec unshare --mount --propagation private bash "$0" "$@"
fi
# shellcheck source=common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
EXPORT_BIN=$(catkin_find --first-only --libexec pgmorl pgmorl_export) || fail "pgmorl_export is not built"
HISTORY_BIN=$(catkin_find --first-only --libexec pgmorl_evolution pgmorl_history) || fail "pgmorl_history is not built"
mounts=()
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
  for m in "${mounts[@]}"; do umount -l "$m" 2>/dev/null; done
  cleanup_common
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

small_disk() {  # small_disk DIR KB: a tmpfs of KB kilobytes on DIR
  mkdir -p "$1"
  mount -t tmpfs -o "size=${2}k" tmpfs "$1" 2>"$WORK/mount.err" || skip "mount -t tmpfs failed: $(cat "$WORK/mount.err")"
  mounts+=("$1")
}
# every file of a run folder is complete
check_complete() {
  local dir=$1 f n
  [[ -f $dir/run_summary.txt ]] && fail "$dir: run_summary.txt marks the unfinished run finished"
  n=$(find "$dir" -name '*.tmp' | wc -l)
  ((n == 0)) || fail "$dir: $n temporaries left: $(find "$dir" -name '*.tmp' | head -n 3)"
  while IFS= read -r f; do
    "$EXPORT_BIN" "$f" --onnx "$WORK/check.onnx" >/dev/null 2>"$WORK/export.err" ||
      fail "$f does not load: $(cat "$WORK/export.err")"
    policies_loaded=$((policies_loaded + 1))
  done < <(find "$dir" -name '*.policy')
  while IFS= read -r f; do
    [[ -s $f ]] || continue
    [[ $(tail -c 1 "$f" | od -An -c | tr -d ' ') == '\n' ]] || fail "$f does not end with a newline (truncated)"
    case $f in
      *.csv)
        awk -F, 'NR == 1 { n = NF } NF != n { print FILENAME ": line " NR " has " NF " fields, the header " n; bad = 1 }
                 END { exit bad }' "$f" >"$WORK/csv.err" || fail "$(head -n 1 "$WORK/csv.err")"
        ;;
      */objs.txt | */elites/*.txt)
        awk -F, '{ for (i = 1; i <= NF; ++i) if ($i !~ /^-?[0-9]+(\.[0-9]+)?$/) { print FILENAME ": line " NR ": " $i; bad = 1 } }
                 END { exit bad }' "$f" >"$WORK/front.err" || fail "not a front file: $(head -n 1 "$WORK/front.err")"
        ;;
    esac
    files_checked=$((files_checked + 1))
  done < <(find "$dir" -type f \( -name '*.csv' -o -name '*.txt' \))
  if [[ -f $dir/checkpoint.bin ]]; then
    "$HISTORY_BIN" "$dir/checkpoint.bin" "$WORK/history" >"$WORK/history.log" 2>&1 ||
      fail "$dir/checkpoint.bin does not load and replay: $(tail -n 2 "$WORK/history.log")"
    rm -rf "$WORK/history"
  fi
}
# run.sh into a tmpfs of KB kilobytes; prints the failure's file
run_full() {  # run_full NAME KB
  local out=$WORK/$1 log=$WORK/$1.log rc msg
  small_disk "$out" "$2"
  run_sh "output_dir:=$out" record:=false markers:=false >"$log" 2>&1
  rc=$?
  [[ $rc -eq 1 ]] || fail "$1: run.sh on a ${2} KB disk exited $rc, not 1"
  msg=$(grep -m 1 -E 'FATAL.*No space left on device' "$log") ||
    fail "$1: no FATAL message with 'No space left on device' in the log"
  failed_file=$(grep -oE "$out/[^: ]+" <<<"$msg" | head -n 1)
  [[ -n $failed_file ]] || fail "$1: the message names no file of the run folder: $msg"
  # run.sh's own last lines: the failure, and the resume command when a checkpoint is there
  local tail_lines
  tail_lines=$(grep -v '^\s*$' "$log" | tail -n 2)
  if [[ -f $out/checkpoint.bin ]]; then
    [[ $tail_lines == "run.sh: the run did not finish (exit 1); its last checkpoint is in $out."*$'\n'"    scripts/run.sh "*" resume:=true" ]] ||
      fail "$1: run.sh does not end with its 'did not finish' line and the resume command: $tail_lines"
  else
    [[ ${tail_lines##*$'\n'} == "run.sh: the run did not finish (exit 1); no checkpoint was written in $out"* ]] ||
      fail "$1: run.sh does not end with its 'did not finish' line: $tail_lines"
  fi
  policies_loaded=0
  files_checked=0
  check_complete "$out"
  echo "full_disk: $1 (${2} KB): the run ended on $failed_file; $files_checked text files and" \
    "$policies_loaded policy files left there are complete, no run_summary.txt$([[ -f $out/checkpoint.bin ]] && echo ', the checkpoint loads')"
}

# ---- A: a few hundred KB ----
run_full small 256

# ---- the run on the ordinary disk, for the sizes and the result ----
run_sh "output_dir:=$WORK/ref" record:=false markers:=false >"$WORK/ref.log" 2>&1 || fail "the run on the ordinary disk failed"
[[ -f $WORK/ref/run_summary.txt ]] || fail "the run on the ordinary disk wrote no run_summary.txt"
# tmpfs counts whole 4 KB pages: every file rounded up
pages_kb() { find "$@" -type f -printf '%s\n' | awk '{ s += int(($1 + 4095) / 4096) * 4 } END { print s + 0 }'; }
policies_kb=$(pages_kb "$WORK/ref/policies")
ckpt_kb=$(pages_kb "$WORK/ref/checkpoint.bin")
echo "full_disk: the run on the ordinary disk: $policies_kb KB of policies, a $ckpt_kb KB checkpoint," \
  "$(pages_kb "$WORK/ref") KB in all"
same_as_ref() {  # same_as_ref DIR: the finished run in DIR equals the run on the ordinary disk
  [[ -f $1/run_summary.txt ]] || fail "$1: no run_summary.txt after the resumed run"
  diff -r "$WORK/ref/policies" "$1/policies" >"$WORK/diff.log" 2>&1 ||
    fail "$1: the archive differs from the run on the ordinary disk: $(head -n 3 "$WORK/diff.log")"
}

# ---- B: the disk fills while the checkpoint of a later stage replaces the earlier one ----
# (one checkpoint fits, the old and new copies together do not); then the disk grows and the run
# resumes from the checkpoint that survived, to the same archive
size_b=$((ckpt_kb * 3 / 2))
run_full checkpoint "$size_b"
[[ -f $WORK/checkpoint/checkpoint.bin ]] || fail "B: no checkpoint survived the full disk"
mount -o remount,size=$((size_b * 4))k "$WORK/checkpoint" || fail "B: cannot grow the tmpfs"
run_sh "output_dir:=$WORK/checkpoint" record:=false markers:=false resume:=true >"$WORK/checkpoint_resumed.log" 2>&1 ||
  fail "B: the resumed run on the grown disk failed (exit $?)"
same_as_ref "$WORK/checkpoint"
echo "full_disk: checkpoint: resumed on a disk of $((size_b * 4)) KB, the archive equals the run on the ordinary disk"

# ---- C: the disk fills while the final archive is written ----
# the finished run's folder without its archive and summary, on a disk with room for half the
# archive: resuming it writes the policies and then fails
mkdir -p "$WORK/src_c"
(cd "$WORK/ref" && tar --exclude=./policies --exclude=./run_summary.txt --exclude=./.lock -cf - .) | tar -xf - -C "$WORK/src_c"
size_c=$(($(pages_kb "$WORK/src_c") + policies_kb / 2))
small_disk "$WORK/archive" "$size_c"
cp -a "$WORK/src_c/." "$WORK/archive/"
run_sh "output_dir:=$WORK/archive" record:=false markers:=false resume:=true >"$WORK/archive.log" 2>&1
rc=$?
[[ $rc -eq 1 ]] || fail "C: run.sh resume:=true on a ${size_c} KB disk exited $rc, not 1"
msg=$(grep -m 1 -E 'FATAL.*No space left on device' "$WORK/archive.log") || fail "C: no FATAL 'No space left on device' line"
failed_file=$(grep -oE "$WORK/archive/[^: ]+" <<<"$msg" | head -n 1)
[[ $failed_file == "$WORK/archive/policies/"* ]] || fail "C: the disk filled at '$failed_file', not in policies/: $msg"
policies_loaded=0
files_checked=0
check_complete "$WORK/archive"
((policies_loaded > 0)) || fail "C: no policy file was written before the disk filled"
[[ -f $WORK/archive/policies/manifest.csv ]] && fail "C: manifest.csv was written though its policies were not"
echo "full_disk: archive (${size_c} KB): the run ended on $failed_file; the $policies_loaded policy files written load," \
  "no manifest.csv, no run_summary.txt"
mount -o remount,size=$((size_c * 2))k "$WORK/archive" || fail "C: cannot grow the tmpfs"
run_sh "output_dir:=$WORK/archive" record:=false markers:=false resume:=true >"$WORK/archive_resumed.log" 2>&1 ||
  fail "C: the resumed run on the grown disk failed (exit $?)"
same_as_ref "$WORK/archive"
echo "full_disk: archive: resumed on a disk of $((size_c * 2)) KB, the archive equals the run on the ordinary disk"
echo "full_disk: PASSED"
