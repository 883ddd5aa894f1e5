#!/usr/bin/python3
"""Report of an experiment: our Table 1, learning curves and fronts, from the run folders of
pgmorl_experiment (scripts/experiment.sh).

    scripts/pgmorl_report.py ROOT [ROOT...] [-o DIR] [--seed N] [--profile paper] [--mix-versions]

ROOT holds results.csv and the run folders <problem>_<profile>/<algorithm>/<seed>/ (each with
curve.csv and policies/manifest.csv). With several ROOTs (e.g. runs of two settings), each problem
and algorithm is taken whole from the first ROOT that has runs of it, so seeds of different
settings are never averaged together; the tables then name the ROOT of every row.

results.csv has one row per finished run. Its last column, code_version, names the code that made
the run: the git commit (40 hex digits, "-dirty" appended when tracked files differed), "unknown"
for a run made before the runner recorded it, or "A+B" for a run started by code A and resumed by
code B. A table of the older header without that column is read as well, every row "unknown".
Every table row names the code versions it averages (commits shortened to 10 hex digits, "unknown
(no provenance)"). Runs of different code versions are not averaged together: the report stops
with exit status 2 and names the problem, algorithm and versions, unless --mix-versions is given;
then the row is averaged and marked "mixed" with every version and its number of runs. "unknown" is
a version of its own, so old runs are never silently pooled with recorded ones.

Writes to DIR (default: the first ROOT's report/):
  table1.md           mean +- std over seeds of HV and sparsity per problem and algorithm, the
                      paper's Table 1 figure beside ours and the ratio; also expected utility,
                      cardinality, env steps, wall time and the code versions
  density.md          per problem and algorithm: the range of sparsity over seeds, whether the
                      paper's figure lies inside it, and how much of each archive's sparsity its
                      few largest gaps make (sparsity is a sum of squared gaps, so a handful of
                      wide ones at the front's ends can outweigh hundreds of narrow ones)
  curves_<p>.png      HV and sparsity per generation (the paper's Fig. 4), mean with a +-1 std
                      band over seeds, the paper's Table 1 means as dashed lines in each
                      algorithm's colour
  fronts_<p>.png      final fronts of all algorithms for one seed (the paper's Figs. 9 and 10;
                      --seed, or the problem's first seed when it has no run of that one;
                      3 objectives: 3-D scatter and a barycentric view of the min-max normalised
                      objectives); each legend entry gives that run's HV against the paper's mean
Exit status 2 with a message when ROOT has no results.csv, the CSV is malformed, or a row would
average runs of different code versions without --mix-versions.
"""
import argparse
import csv
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# The paper's Table 1 (mean of 6 runs): (HV, sparsity) per problem and algorithm, in objective units.
PAPER = {
    "half_cheetah_v2": {"pgmorl": (5.77e6, 0.44e3), "ra": (5.66e6, 15.87e3), "pfa": (5.75e6, 3.81e3),
                        "moead": (5.61e6, 16.96e3), "random": (5.69e6, 1.09e3), "meta": (5.18e6, 2.13e3)},
    "hopper_v2": {"pgmorl": (2.02e7, 0.50e4), "ra": (1.96e7, 5.99e4), "pfa": (1.90e7, 3.96e4),
                  "moead": (2.03e7, 2.73e4), "random": (1.88e7, 1.20e4), "meta": (1.25e7, 4.84e4)},
    "swimmer_v2": {"pgmorl": (2.57e4, 0.99e1), "ra": (2.33e4, 4.43e1), "pfa": (2.35e4, 2.49e1),
                   "moead": (2.42e4, 5.64e1), "random": (2.38e4, 1.94e1), "meta": (1.23e4, 2.44e1)},
    "ant_v2": {"pgmorl": (6.35e6, 0.37e4), "ra": (5.98e6, 5.50e4), "pfa": (6.23e6, 1.56e4),
               "moead": (6.28e6, 1.97e4), "random": (5.54e6, 1.13e4), "meta": (2.40e6, 1.56e4)},
    "walker2d_v2": {"pgmorl": (4.82e6, 0.04e4), "ra": (4.15e6, 0.74e4), "pfa": (4.16e6, 0.37e4),
                    "moead": (4.44e6, 1.28e4), "random": (4.11e6, 0.07e4), "meta": (2.10e6, 2.10e4)},
    "humanoid_v2": {"pgmorl": (4.64e7, 0.19e4), "ra": (3.53e7, 4.50e4), "pfa": (3.70e7, 0.38e4),
                    "moead": (4.65e7, 3.82e4), "random": (3.21e7, 0.42e4)},
    "hopper_v3": {"pgmorl": (3.74e10, 0.03e3), "ra": (3.50e10, 0.61e3), "moead": (3.64e10, 0.58e3),
                  "random": (3.36e10, 0.27e3), "meta": (2.15e10, 12.48e3)},
}
PROBLEMS = ["half_cheetah_v2", "hopper_v2", "swimmer_v2", "ant_v2", "walker2d_v2", "humanoid_v2", "hopper_v3"]
ALGORITHMS = ["pgmorl", "pgmorl_plus", "ra", "pfa", "moead", "random", "meta"]
COLOURS = {"pgmorl": "tab:red", "pgmorl_plus": "tab:brown", "ra": "tab:blue", "pfa": "tab:green",
           "moead": "tab:purple", "random": "tab:orange", "meta": "tab:gray"}


# A code_version is one or more versions joined with '+' (started by the first, resumed by the others),
# each a 40-hex commit, possibly "-dirty", or "unknown" for code that recorded nothing.
VERSION_PART = re.compile(r"^(unknown|[0-9a-f]{40}(-dirty)?)$")
UNKNOWN = "unknown"


def fail(msg):
    sys.stderr.write("pgmorl_report: %s\n" % msg)
    sys.exit(2)


def read_results(path):
    if not os.path.isfile(path):
        fail("%s: no results table (run scripts/experiment.sh first)" % path)
    rows = []
    with open(path) as f:
        reader = csv.DictReader(f)
        need = {"problem", "algorithm", "seed", "profile", "hypervolume", "sparsity"}
        if not reader.fieldnames or not need.issubset(reader.fieldnames):
            fail("%s: header lacks %s" % (path, ", ".join(sorted(need - set(reader.fieldnames or [])))))
        versioned = "code_version" in reader.fieldnames
        for n, r in enumerate(reader, start=2):
            if None in r:  # e.g. rows of the current layout appended under the older header
                fail("%s line %d: %d fields, the header has %d" % (
                    path, n, len(reader.fieldnames) + len(r[None]), len(reader.fieldnames)))
            if not versioned:
                r["code_version"] = UNKNOWN  # the older header: runs made before provenance was recorded
            elif not r["code_version"] or not all(VERSION_PART.match(v) for v in r["code_version"].split("+")):
                fail("%s line %d: code_version '%s' is not a 40-hex commit (optionally -dirty) or 'unknown', "
                     "or several joined with '+'" % (path, n, r["code_version"] or ""))
            try:
                for k in ("hypervolume", "sparsity", "expected_utility", "wall_seconds"):
                    r[k] = float(r[k])
                for k in ("seed", "env_steps", "cardinality", "archive_size"):
                    r[k] = int(r[k])
            except (KeyError, ValueError, TypeError) as e:
                fail("%s line %d: %s" % (path, n, e))
            rows.append(r)
    return rows


def merge(tables):
    """Rows of every (problem, algorithm, profile) from the first (root, rows) that has any, each
    tagged with its root in "_root"."""
    owner = {}
    merged = []
    for root, rows in tables:
        for r in rows:
            if owner.setdefault((r["problem"], r["algorithm"], r["profile"]), root) == root:
                r["_root"] = root
                merged.append(r)
    return merged


def select(rows, profile, problem, algorithm=None, seed=None):
    """The rows of one problem (and algorithm, and seed, where given) at the profile."""
    return [r for r in rows if r["problem"] == problem and r["profile"] == profile
            and algorithm in (None, r["algorithm"]) and seed in (None, r["seed"])]


def mean_std(v):
    v = np.asarray(v, dtype=float)
    return float(v.mean()), (float(v.std(ddof=1)) if v.size > 1 else 0.0)


def fmt(x):
    return "%.3g" % x


def groups(rows, profile):
    """(problem, algorithm, rows) for every pair with runs of the profile, in Table 1's order."""
    for p in PROBLEMS:
        for a in ALGORITHMS:
            sel = select(rows, profile, p, a)
            if sel:
                yield p, a, sel


def short_version(v):
    """A code_version as the tables show it: commits cut to 10 hex digits, '-dirty' and '+' kept."""
    if v == UNKNOWN:
        return "unknown (no provenance)"
    return "+".join(p if p == UNKNOWN else p[:10] + ("-dirty" if p.endswith("-dirty") else "") for p in v.split("+"))


def version_counts(sel):
    """{code_version: number of runs} of a row's runs."""
    counts = {}
    for r in sel:
        counts[r["code_version"]] = counts.get(r["code_version"], 0) + 1
    return counts


def versions_cell(sel):
    """The 'code version' cell: the one version of a row's runs, or 'mixed: ...' with every version and
    its number of runs (only reachable with --mix-versions)."""
    counts = version_counts(sel)
    if len(counts) == 1:
        return short_version(next(iter(counts)))
    return "mixed: " + ", ".join("%s (%d)" % (short_version(v), n) for v, n in sorted(counts.items()))


def check_versions(rows, profile):
    """Fails naming every problem and algorithm whose runs come from different code versions: their mean
    would mix the effects of two programs into one figure."""
    bad = []
    for p, a, sel in groups(rows, profile):
        if len(version_counts(sel)) > 1:
            seeds = {}
            for r in sel:
                seeds.setdefault(r["code_version"], []).append(r["seed"])
            bad.append("%s %s: %s" % (p, a, ", ".join(
                "%s (seed%s %s)" % (short_version(v), "s" if len(s) > 1 else "", ", ".join(str(x) for x in sorted(s)))
                for v, s in sorted(seeds.items()))))
    if bad:
        fail("runs of different code versions would be averaged together (pass --mix-versions to average them "
             "anyway; the rows are then marked mixed):\n  " + "\n  ".join(bad))


def runs_column(sel, several):
    """The ' runs from |' cell of a row when the report merges several roots, else nothing."""
    return " %s |" % sel[0]["_root"] if several else ""


def header(names, columns, several):
    """A markdown header and its rule, with the 'runs from' column when several roots are merged."""
    return [names + (" runs from |" if several else ""), "|---" * (columns + int(several)) + "|"]


def table(rows, profile, several=False):
    out = header("| problem | algorithm | seeds | HV ours (mean ± std) | HV paper | ours/paper | sparsity ours (mean ± std) "
                 "| sparsity paper | ours/paper | expected utility | cardinality | env steps | wall [min] | code version |", 14,
                 several)
    for p, a, sel in groups(rows, profile):
        hv, hv_s = mean_std([r["hypervolume"] for r in sel])
        sp, sp_s = mean_std([r["sparsity"] for r in sel])
        eu, _ = mean_std([r["expected_utility"] for r in sel])
        card, _ = mean_std([r["cardinality"] for r in sel])
        steps, _ = mean_std([r["env_steps"] for r in sel])
        wall, _ = mean_std([r["wall_seconds"] / 60.0 for r in sel])
        paper = PAPER.get(p, {}).get(a) if profile == "paper" else None
        phv = fmt(paper[0]) if paper else "-"
        psp = fmt(paper[1]) if paper else "-"
        rhv = "%.3f" % (hv / paper[0]) if paper else "-"
        rsp = "%.2f" % (sp / paper[1]) if paper else "-"
        out.append("| %s | %s | %d | %s ± %s | %s | %s | %s ± %s | %s | %s | %s | %.0f | %s | %.0f | %s |" % (
            p, a, len(sel), fmt(hv), fmt(hv_s), phv, rhv, fmt(sp), fmt(sp_s), psp, rsp, fmt(eu), card,
            fmt(steps), wall, versions_cell(sel)) + runs_column(sel, several))
    return "\n".join(out) + "\n"


def largest_gaps_share(pts, k=3):
    """Share of the sparsity sum (squared gaps between neighbours along each objective, sorted
    independently) made by the k largest gaps of each objective; nan for fewer than 2 points."""
    if len(pts) < 2:
        return float("nan")
    total = top = 0.0
    for j in range(pts.shape[1]):
        g2 = np.sort(np.diff(np.sort(pts[:, j])) ** 2)
        total += g2.sum()
        top += g2[-k:].sum()
    return top / total if total > 0 else float("nan")


def run_dir(r, profile):
    return os.path.join(r["_root"], "%s_%s" % (r["problem"], profile), r["algorithm"], str(r["seed"]))


def density(rows, profile, k=3, several=False):
    out = header("| problem | algorithm | seeds | sparsity min | median | max | paper | paper inside [min, max] "
                 "| share of the %d largest gaps per objective (mean over seeds) | code version |" % k, 10, several)
    for p, a, sel in groups(rows, profile):
        sp = np.array([r["sparsity"] for r in sel])
        shares = []
        for r in sel:
            path = os.path.join(run_dir(r, profile), "policies", "manifest.csv")
            if os.path.isfile(path):
                shares.append(largest_gaps_share(read_front(path)[1], k))
        shares = [x for x in shares if not math.isnan(x)]
        paper = PAPER.get(p, {}).get(a) if profile == "paper" else None
        inside = "-" if not paper else ("yes" if sp.min() <= paper[1] <= sp.max() else "no")
        out.append("| %s | %s | %d | %s | %s | %s | %s | %s | %s | %s |" % (
            p, a, len(sel), fmt(sp.min()), fmt(float(np.median(sp))), fmt(sp.max()),
            fmt(paper[1]) if paper else "-", inside,
            ("%.2f (%d)" % (float(np.mean(shares)), len(shares))) if shares else "-",
            versions_cell(sel)) + runs_column(sel, several))
    return "\n".join(out) + "\n"


def save(fig, outdir, kind, problem):
    name = os.path.join(outdir, "%s_%s.png" % (kind, problem))
    fig.savefig(name, dpi=90, bbox_inches="tight")  # keeps a legend beside the panels inside the image
    plt.close(fig)
    return name


def read_curve(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return np.array([[float(r["hypervolume"]), float(r["sparsity"])] for r in rows])


def curves(rows, profile, outdir):
    made = []
    for p in PROBLEMS:
        fig, ax = plt.subplots(1, 2, figsize=(14, 4.5))
        any_curve = False
        for a in ALGORITHMS:
            sel = select(rows, profile, p, a)
            cs = []
            for r in sel:
                path = os.path.join(run_dir(r, profile), "curve.csv")
                if os.path.isfile(path):
                    c = read_curve(path)
                    if len(c):  # META writes its front once, at the end: no curve to draw
                        cs.append(c)
            if not cs:
                continue
            n = min(len(c) for c in cs)
            stack = np.stack([c[:n] for c in cs])  # seeds x stages x 2
            g = np.arange(n)
            mixed = " mixed versions" if len(version_counts(sel)) > 1 else ""
            paper = PAPER.get(p, {}).get(a) if profile == "paper" else None
            for k, title in enumerate(["hypervolume", "sparsity"]):
                m = stack[:, :, k].mean(axis=0)
                s = stack[:, :, k].std(axis=0, ddof=1) if len(cs) > 1 else np.zeros(n)
                of = "" if len(cs) == len(sel) else " of %d" % len(sel)  # runs collected without their curve
                ax[k].plot(g, m, color=COLOURS[a],
                           label="%s (%d%s seed%s%s)" % (a, len(cs), of, "s" if len(cs) > 1 or of else "", mixed))
                ax[k].fill_between(g, m - s, m + s, color=COLOURS[a], alpha=0.2)
                if paper:  # the paper gives final means only (Table 1): a level to reach, not a curve
                    ax[k].axhline(paper[k], color=COLOURS[a], ls="--", lw=1.0,
                                  label="%s, paper's mean: HV %s, sparsity %s" % (a, fmt(paper[0]), fmt(paper[1])))
                ax[k].set_title(title)
                ax[k].set_xlabel("generation (0 = after warm-up)")
            any_curve = True
        if not any_curve:
            plt.close(fig)
            continue
        ax[1].set_yscale("log")
        # one legend beside both panels (they share the algorithms), so that it hides no curve
        handles, labels = ax[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="center right", fontsize=8)
        fig.suptitle("%s (%s profile): mean ± 1 std over seeds" % (p, profile))
        fig.tight_layout(rect=(0, 0, 0.79, 1))
        made.append(save(fig, outdir, "curves", p))
    return made


def read_front(path):
    with open(path) as f:
        reader = csv.reader(f)
        header = next(reader)
        cols = [i for i, h in enumerate(header) if h.startswith("obj_")]
        names = [header[i][4:].replace("_", " ") for i in cols]
        pts = np.array([[float(row[i]) for i in cols] for row in reader if row])
    return names, pts.reshape(-1, len(cols))


def fronts(rows, profile, seed, outdir):
    made = []
    for p in PROBLEMS:
        data = {}
        names = None
        seeds = sorted({r["seed"] for r in select(rows, profile, p)})
        if not seeds:
            continue
        shown = seed if seed in seeds else seeds[0]  # a problem without that seed is drawn at its first seed
        labels = {}
        for a in ALGORITHMS:
            sel = select(rows, profile, p, a, shown)
            path = os.path.join(run_dir(sel[0], profile), "policies", "manifest.csv") if sel else ""
            if path and os.path.isfile(path):
                names, pts = read_front(path)
                if len(pts):
                    data[a] = pts
                    paper = PAPER.get(p, {}).get(a) if profile == "paper" else None
                    hv = sel[0]["hypervolume"]
                    labels[a] = "%s (%d): HV %s%s" % (a, len(pts), fmt(hv), (", %.2f of the paper's mean %s" % (
                        hv / paper[0], fmt(paper[0]))) if paper else "")
        if not data:
            continue
        m = next(iter(data.values())).shape[1]
        if m == 2:
            fig, ax = plt.subplots(figsize=(7, 5.5))
            for a, pts in data.items():
                o = np.argsort(pts[:, 0])
                ax.plot(pts[o, 0], pts[o, 1], "o-", ms=3, lw=0.8, color=COLOURS[a], label=labels[a])
            ax.set_xlabel(names[0])
            ax.set_ylabel(names[1])
            ax.legend(fontsize=8)
        else:
            fig = plt.figure(figsize=(12, 5))
            ax3 = fig.add_subplot(1, 2, 1, projection="3d")
            ax2 = fig.add_subplot(1, 2, 2)
            allp = np.vstack(list(data.values()))
            lo, hi = allp.min(axis=0), allp.max(axis=0)
            corners = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, math.sqrt(3) / 2]])
            for a, pts in data.items():
                ax3.scatter(pts[:, 0], pts[:, 1], pts[:, 2], s=3, color=COLOURS[a], label=labels[a])
                z = (pts[:, :3] - lo[:3]) / np.where(hi[:3] > lo[:3], hi[:3] - lo[:3], 1.0)
                s = z.sum(axis=1, keepdims=True)
                b = np.where(s > 0, z / np.where(s > 0, s, 1.0), 1.0 / 3)
                xy = b @ corners
                ax2.scatter(xy[:, 0], xy[:, 1], s=3, color=COLOURS[a], label=a)
            ax3.set_xlabel(names[0])
            ax3.set_ylabel(names[1])
            ax3.set_zlabel(names[2])
            ax3.legend(fontsize=8)
            ax2.plot(*np.vstack([corners, corners[:1]]).T, "k-", lw=0.8)
            for k in range(3):
                ax2.annotate(names[k], corners[k], ha="center", va="bottom" if k == 2 else "top", fontsize=8)
            ax2.set_aspect("equal")
            ax2.axis("off")
            ax2.set_title("barycentric view of min-max normalised objectives", fontsize=9)
        fig.suptitle("%s (%s profile), seed %d: final fronts" % (p, profile, shown))
        fig.tight_layout()
        made.append(save(fig, outdir, "fronts", p))
    return made


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("roots", nargs="+", metavar="ROOT")
    ap.add_argument("-o", "--out", default=None)
    ap.add_argument("--seed", type=int, default=0, help="seed whose fronts are drawn (default 0)")
    ap.add_argument("--profile", default="paper")
    ap.add_argument("--mix-versions", action="store_true",
                    help="average runs of different code versions (such rows are marked mixed)")
    args = ap.parse_args()
    for root in args.roots:
        if not os.path.isdir(root):
            fail("%s: not a folder" % root)
    if len(set(os.path.realpath(r) for r in args.roots)) < len(args.roots):
        fail("a ROOT is named twice")
    out = args.out or os.path.join(args.roots[0], "report")
    rows = merge([(root, read_results(os.path.join(root, "results.csv"))) for root in args.roots])
    if not args.mix_versions:
        check_versions(rows, args.profile)  # before anything is written: a refused report leaves DIR as it was
    os.makedirs(out, exist_ok=True)
    several = len(args.roots) > 1
    with open(os.path.join(out, "table1.md"), "w") as f:
        f.write("Our Table 1 (%s profile): mean ± sample std over seeds; the paper's Table 1 means beside ours. "
                "HV with the origin as reference point. Code version: the commit of the code that made the runs "
                "(10 hex digits; 'unknown (no provenance)' for runs made before the runner recorded it).\n\n"
                % args.profile)
        f.write(table(rows, args.profile, several))
    with open(os.path.join(out, "density.md"), "w") as f:
        f.write("Density (%s profile): sparsity over seeds (lower is denser) and the share of each final archive's "
                "sparsity that its 3 largest gaps per objective make, from policies/manifest.csv.\n\n" % args.profile)
        f.write(density(rows, args.profile, several=several))
    made = curves(rows, args.profile, out) + fronts(rows, args.profile, args.seed, out)
    print("pgmorl_report: %s/table1.md, density.md and %d figures: %s" % (out, len(made), " ".join(os.path.basename(m) for m in made)))


if __name__ == "__main__":
    main()
