#!/usr/bin/env python3
"""Where a problem's hypervolume is won or lost, per seed, from committed run folders.

usage: scripts/pgmorl_front_account.py ROOT PROBLEM [ALGORITHM ...] [--profile paper]

ROOT holds <problem>_<profile>/<algorithm>/<seed>/ run folders (policies/manifest.csv, curve.csv),
e.g. docs/results/reference_trf. For every seed it prints the final archive's size and hypervolume
(origin as the reference point, recomputed here from the manifest), the best value of each
objective with the other objectives of that policy, and the share of the final hypervolume gained
in the last quarter of the iterations (from curve.csv). With two objectives it also prints the
correlation over seeds between the hypervolume and each objective's best value: which end of the
front decides a seed's figure.
"""
import argparse
import csv
import math
import os
import sys


def read_manifest(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    keys = [k for k in rows[0] if k.startswith("obj_")] if rows else []
    return keys, [tuple(float(r[k]) for k in keys) for r in rows]


def hv2(points):
    """Area dominated by 2-D points above the origin (staircase sum)."""
    area, best_y = 0.0, 0.0
    for x, y in sorted(points, key=lambda p: -p[0]):
        if x > 0 and y > best_y:
            area += x * (y - best_y)
            best_y = y
    return area


def hv_any(points):
    """Hypervolume above the origin for any number of objectives, by slicing along the last one."""
    pts = [p for p in points if all(v > 0 for v in p)]
    if not pts:
        return 0.0
    if len(pts[0]) == 2:
        return hv2(pts)
    pts.sort(key=lambda p: -p[-1])
    total, prev = 0.0, None
    for i, p in enumerate(pts):
        top = p[-1]
        nxt = pts[i + 1][-1] if i + 1 < len(pts) else 0.0
        if top > nxt:
            total += (top - nxt) * hv_any([q[:-1] for q in pts[: i + 1]])
    return total


def last_quarter_gain(curve_path):
    if not os.path.isfile(curve_path):
        return float("nan")
    with open(curve_path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return float("nan")
    its = [int(r["iterations"]) for r in rows]
    hvs = [float(r["hypervolume"]) for r in rows]
    before = [h for i, h in zip(its, hvs) if i <= 0.75 * its[-1]]
    if not before or before[-1] <= 0:
        return float("nan")
    return hvs[-1] / before[-1] - 1.0


def corr(xs, ys):
    n = len(xs)
    if n < 3:
        return float("nan")
    mx, my = sum(xs) / n, sum(ys) / n
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    sxx = sum((x - mx) ** 2 for x in xs)
    syy = sum((y - my) ** 2 for y in ys)
    return sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("root")
    ap.add_argument("problem")
    ap.add_argument("algorithms", nargs="*", default=["pgmorl"])
    ap.add_argument("--profile", default="paper")
    a = ap.parse_args()
    found = False
    for alg in a.algorithms:
        base = os.path.join(a.root, "%s_%s" % (a.problem, a.profile), alg)
        if not os.path.isdir(base):
            print("pgmorl_front_account: no run folders in %s" % base, file=sys.stderr)
            continue
        seeds = sorted((d for d in os.listdir(base) if d.isdigit()), key=int)
        stats = []
        for s in seeds:
            man = os.path.join(base, s, "policies", "manifest.csv")
            if not os.path.isfile(man):
                continue
            keys, pts = read_manifest(man)
            if not pts:
                continue
            found = True
            hv = hv_any(pts)
            best = [max(pts, key=lambda p, j=j: p[j]) for j in range(len(keys))]
            gain = last_quarter_gain(os.path.join(base, s, "curve.csv"))
            ends = "  ".join("best %s %.4g at (%s)" % (keys[j][4:], best[j][j], ", ".join("%.4g" % v for v in best[j]))
                             for j in range(len(keys)))
            print("%s %s seed %s: %d points, HV %.4g, last-quarter gain %s | %s" % (
                a.problem, alg, s, len(pts), hv, "-" if math.isnan(gain) else "%.2f%%" % (100 * gain), ends))
            stats.append((hv, [b[j] for j, b in enumerate(best)]))
        if len(stats) >= 3:
            for j in range(len(stats[0][1])):
                print("%s %s: correlation over %d seeds of HV with the best %s: %.2f" % (
                    a.problem, alg, len(stats), keys[j][4:], corr([h for h, _ in stats], [e[j] for _, e in stats])))
    return 0 if found else 1


if __name__ == "__main__":
    sys.exit(main())
