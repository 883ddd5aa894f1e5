#!/bin/bash
# Redraws the README's figures from their committed sources:
#   node_graph.png  from node_graph.dot (graphviz `dot`)
#   fronts.png      from docs/results/**/policies/manifest.csv and run_summary.txt (plot_fronts.py)
# Needs Debian's graphviz (apt-get install graphviz) and Debian's python3 with matplotlib
# (python3-matplotlib). Neither is installed by scripts/install_deps.sh: they are only needed to redraw
# these docs, never to build, run or test pgmorl.
# Usage: docs/figures/make_figures.sh   (from any folder)
set -euo pipefail
export PATH=/usr/bin:$PATH  # Debian's python3 first: it is the one with matplotlib
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if ! command -v dot > /dev/null; then
  echo "make_figures.sh: graphviz's dot not found (apt-get install graphviz)" >&2
  exit 2
fi
dot -Tpng -Gdpi=80 "$here/node_graph.dot" -o "$here/node_graph.png"
echo "wrote docs/figures/node_graph.png"
python3 "$here/plot_fronts.py" -o "$here/fronts.png" > /dev/null
echo "wrote docs/figures/fronts.png"
