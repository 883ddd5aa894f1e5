#!/usr/bin/env bash
# Creates (or refreshes) a catkin workspace whose src/ links the repo root (package pgmorl)
# and every pgmorl_* sub-package and examples/* package; prints the workspace path.  Usage: scripts/make_ws.sh [WS]
# (default <repo>/.ws, which is gitignored): catkin_make needs every package under one src/ folder.
set -euo pipefail
REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
WS=${1:-$REPO/.ws}
mkdir -p "$WS/src"
WS=$(cd "$WS" && pwd)
ln -sfn "$REPO" "$WS/src/pgmorl"
# the example packages too (examples/*: problems brought from outside pgmorl's own packages)
for d in "$REPO"/pgmorl_* "$REPO"/examples/*; do
  [[ -f "$d/package.xml" ]] && ln -sfn "$d" "$WS/src/$(basename "$d")"
done
# drop links to sub-packages that no longer exist
for l in "$WS"/src/*; do [[ -L "$l" && ! -e "$l" ]] && rm -f "$l"; done
[[ -e "$WS/src/CMakeLists.txt" ]] || ln -sfn /usr/share/catkin/cmake/toplevel.cmake "$WS/src/CMakeLists.txt"
echo "$WS"
