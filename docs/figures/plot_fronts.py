#!/usr/bin/python3
"""Draws docs/figures/fronts.png, the README's picture of a front, from committed run folders.

Left: MO-HalfCheetah-v2 at the paper's budget, seed 0, the final front of every algorithm (PGMORL with the
default prediction fit, the baselines as run by scripts/experiment.sh). Right: MO-Hopper-v3 at the paper's
budget, seed 0, PGMORL's archive of three objectives, speed against jump
height with energy efficiency as colour. Reads only policies/manifest.csv and run_summary.txt, so it needs no build.

Usage: docs/figures/plot_fronts.py [-o docs/figures/fronts.png]   (Debian's python3 with matplotlib)
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS = os.path.join(HERE, "..", "results")

# (label, run folder relative to docs/results, marker, colour); PGMORL last so it is drawn on top.
CHEETAH = [
    ("RANDOM", "half_cheetah_v2_paper/random/0", "x", "#999999"),
    ("META", "half_cheetah_v2_paper/meta/0", "v", "#8c564b"),
    ("PFA", "half_cheetah_v2_paper/pfa/0", "s", "#9467bd"),
    ("MOEA/D", "half_cheetah_v2_paper/moead/0", "^", "#2ca02c"),
    ("RA", "half_cheetah_v2_paper/ra/0", "D", "#ff7f0e"),
    ("PGMORL", "reference_trf/half_cheetah_v2_paper/pgmorl/0", "o", "#d62728"),
]
HOPPER = "reference_trf/hopper_v3_paper/pgmorl/0"


def read_manifest(run):
    """Objective names (from the obj_ columns), objective rows and generations of a run's archive."""
    path = os.path.join(RESULTS, run, "policies", "manifest.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no policies")
    names = [k for k in rows[0] if k.startswith("obj_")]
    objs = [[float(r[k]) for k in names] for r in rows]
    gens = [int(r["generation"]) for r in rows]
    return [n[4:].replace("_", " ") for n in names], objs, gens


def read_summary(run):
    path = os.path.join(RESULTS, run, "run_summary.txt")
    out = {}
    with open(path) as f:
        for line in f:
            key, _, value = line.strip().partition(" ")
            out[key] = value
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--out", default=os.path.join(HERE, "fronts.png"))
    args = ap.parse_args()

    fig = plt.figure(figsize=(12.5, 5.2))

    ax = fig.add_subplot(1, 2, 1)
    for label, run, marker, colour in CHEETAH:
        names, objs, _ = read_manifest(run)
        s = read_summary(run)
        hv = float(s["hypervolume"])
        pts = sorted(objs)
        ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=14 if label == "PGMORL" else 10,
                   marker=marker, color=colour, alpha=0.85,
                   label=f"{label}: {len(pts)} policies, HV {hv:.3g}")
    ax.set_xlabel(names[0])
    ax.set_ylabel(names[1])
    ax.set_title("MO-HalfCheetah-v2, paper budget (30 M env steps), seed 0")
    ax.legend(fontsize=8, loc="lower left")
    ax.grid(alpha=0.3)

    names, objs, _ = read_manifest(HOPPER)
    s = read_summary(HOPPER)
    # Three objectives read best flat: two on the axes, the third as colour.
    ax3 = fig.add_subplot(1, 2, 2)
    order = sorted(range(len(objs)), key=lambda i: objs[i][2])
    sc = ax3.scatter([objs[i][0] for i in order], [objs[i][1] for i in order], c=[objs[i][2] for i in order],
                     cmap="viridis", s=6)
    ax3.set_xlabel(names[0])
    ax3.set_ylabel(names[1])
    ax3.grid(alpha=0.3)
    steps = float(s["env_steps"]) / 1e6
    ax3.set_title(f"MO-Hopper-v3 PGMORL, paper budget ({steps:.0f} M env steps), seed 0\n"
                  f"{len(objs)} policies, HV {float(s['hypervolume']):.3g} (3 objectives)", fontsize=11)
    cb = fig.colorbar(sc, ax=ax3)
    cb.set_label(names[2])

    fig.tight_layout()
    fig.savefig(args.out, dpi=90)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
