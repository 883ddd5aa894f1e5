#!/usr/bin/python3
"""Plots bench_parity's CSV (problem,impl,seed,iteration,wF): mean +- sd over seeds of the evaluated
scalarised objective w.F per iteration, ours vs torch_ref, one panel per problem.
Usage: /usr/bin/python3 scripts/plot_parity.py parity.csv out.png"""
import csv
import sys
from collections import defaultdict

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

if len(sys.argv) != 3:
    sys.exit(__doc__)
curves = defaultdict(lambda: defaultdict(dict))  # problem -> impl -> seed -> {iteration: wF}
with open(sys.argv[1]) as f:
    for row in csv.DictReader(f):
        curves[row["problem"]][row["impl"]].setdefault(row["seed"], {})[int(row["iteration"])] = float(row["wF"])
problems = sorted(curves)
fig, axes = plt.subplots(1, len(problems), figsize=(6 * len(problems), 4), squeeze=False)
for ax, prob in zip(axes[0], problems):
    for impl, colour in (("ours", "tab:blue"), ("torch", "tab:orange")):
        seeds = curves[prob].get(impl)
        if not seeds:
            continue
        its = sorted(next(iter(seeds.values())))
        data = np.array([[s[i] for i in its] for s in seeds.values()])
        mean, sd = data.mean(0), data.std(0, ddof=1) if len(data) > 1 else np.zeros(len(its))
        ax.plot(its, mean, color=colour, label="%s (%d seeds)" % (impl, len(data)))
        ax.fill_between(its, mean - sd, mean + sd, color=colour, alpha=0.2)
    ax.set_title(prob)
    ax.set_xlabel("iteration (2048 x 4 env steps each)")
    ax.set_ylabel("evaluated w . F")
    ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=100)
