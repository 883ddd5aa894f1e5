#!/usr/bin/env python3
"""Pictures of a Pareto analysis written by pgmorl_analyze.

usage: pgmorl_analysis_plot.py OUT_DIR FAMILIES_CSV MANIFEST_CSV
Reads families.csv (policy_id,family,embed_x,embed_y), the manifest (objectives), OUT_DIR/front.csv
(segments or triangles) and, when present, OUT_DIR/table4.csv and OUT_DIR/methods.csv; writes
embedding.png (embedding coloured by family), front.png (objectives coloured by family),
continuous_front.png (the continuous front per family; 3 objectives also continuous_front_flat.png,
the barycentric view), table4.png and methods.png.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    out, fam_path, manifest_path = sys.argv[1:]
    fam = read_csv(fam_path)
    man = read_csv(manifest_path)
    names = [c[4:] for c in man[0].keys() if c.startswith("obj_")]
    obj = {int(r["policy_id"]): [float(r["obj_" + n]) for n in names] for r in man}
    family = {int(r["policy_id"]): int(r["family"]) for r in fam}
    k = max(family.values()) + 1
    cmap = plt.get_cmap("tab10" if k <= 10 else "tab20")
    colour = lambda f: cmap(f % cmap.N) if f >= 0 else "0.5"  # noqa: E731
    ids = [int(r["policy_id"]) for r in fam]

    fig, ax = plt.subplots(figsize=(5, 4.5))
    for f in range(k):
        xs = [float(r["embed_x"]) for r in fam if int(r["family"]) == f]
        ys = [float(r["embed_y"]) for r in fam if int(r["family"]) == f]
        ax.scatter(xs, ys, s=14, color=colour(f), label="family %d" % f)
    ax.set_title("embedding of the policy parameters")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "embedding.png"), dpi=120)
    plt.close(fig)

    three = len(names) == 3
    front = read_csv(os.path.join(out, "front.csv"))

    def axes3(title):
        fig = plt.figure(figsize=(6, 5))
        ax = fig.add_subplot(111, projection="3d") if three else fig.add_subplot(111)
        ax.set_xlabel(names[0])
        ax.set_ylabel(names[1])
        if three:
            ax.set_zlabel(names[2])
        ax.set_title(title)
        return fig, ax

    fig, ax = axes3("archive coloured by family")
    for f in range(k):
        pts = [obj[i] for i in ids if family[i] == f]
        ax.scatter(*zip(*pts), s=14, color=colour(f), label="family %d" % f)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "front.png"), dpi=120)
    plt.close(fig)

    fig, ax = axes3("continuous Pareto front (grey: between families)")
    for r in front:
        vs = [int(r[c]) for c in ("v0", "v1", "v2") if r[c] != ""]
        f = int(r["family"])
        pts = [obj[v] for v in vs]
        if three:
            from mpl_toolkits.mplot3d.art3d import Poly3DCollection

            ax.add_collection3d(Poly3DCollection([pts], facecolor=colour(f), alpha=0.25 if f < 0 else 0.6,
                                                 edgecolor="k", linewidth=0.1))
        else:
            ax.plot(*zip(*pts), color=colour(f), linestyle=":" if f < 0 else "-", linewidth=1.5)
    for f in range(k):
        pts = [obj[i] for i in ids if family[i] == f]
        ax.scatter(*zip(*pts), s=8, color=colour(f))
    fig.tight_layout()
    fig.savefig(os.path.join(out, "continuous_front.png"), dpi=120)
    plt.close(fig)

    if three:
        # barycentric view: min-max normalised objectives projected along (1, 1, 1), as the mesh is built
        lo = [min(v[d] for v in obj.values()) for d in range(3)]
        hi = [max(v[d] for v in obj.values()) for d in range(3)]
        span = [h - l if h > l else 1.0 for l, h in zip(lo, hi)]

        def flat(v):
            g = [(v[d] - lo[d]) / span[d] for d in range(3)]
            return ((g[0] - g[1]) / 2 ** 0.5, (g[0] + g[1] - 2 * g[2]) / 6 ** 0.5)

        fig, ax = plt.subplots(figsize=(6, 5))
        for r in front:
            vs = [int(r[c]) for c in ("v0", "v1", "v2") if r[c] != ""]
            f = int(r["family"])
            ax.add_patch(plt.Polygon([flat(obj[v]) for v in vs], facecolor=colour(f),
                                     alpha=0.25 if f < 0 else 0.55, edgecolor="k", linewidth=0.2))
        for f in range(k):
            pts = [flat(obj[i]) for i in ids if family[i] == f]
            ax.scatter(*zip(*pts), s=6, color=colour(f), label="family %d" % f)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("(f1 - f2) / sqrt 2, normalised (f = %s)" % ", ".join(names))
        ax.set_ylabel("(f1 + f2 - 2 f3) / sqrt 6, normalised")
        ax.set_title("continuous front, barycentric view (grey: between families)")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "continuous_front_flat.png"), dpi=120)
        plt.close(fig)

    t4 = os.path.join(out, "table4.csv")
    if os.path.exists(t4):
        rows = read_csv(t4)
        fig, ax = plt.subplots(figsize=(5, 4))
        for kind, c in (("intra", "tab:blue"), ("inter", "tab:red")):
            errs = [100 * float(r["relative_error"]) for r in rows if r["kind"] == kind]
            if errs:
                ax.hist(errs, bins=40, alpha=0.6, color=c, label="%s-family (mean %.2f%%)" % (kind, sum(errs) / len(errs)))
        ax.set_xlabel("relative error [%]")
        ax.set_ylabel("targets")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "table4.png"), dpi=120)
        plt.close(fig)

    mc = os.path.join(out, "methods.csv")
    if os.path.exists(mc):
        rows = read_csv(mc)
        methods = [m for m in ("tsne", "pca", "isomap", "lle") if any(r["method"] == m for r in rows)]
        fig, axs = plt.subplots(1, len(methods), figsize=(4 * len(methods), 3.8), squeeze=False)
        for ax, m in zip(axs[0], methods):
            sel = [r for r in rows if r["method"] == m]
            ax.scatter([float(r["embed_x"]) for r in sel], [float(r["embed_y"]) for r in sel], s=10,
                       color=[colour(int(r["family"])) for r in sel])
            ax.set_title("%s (ARI vs t-SNE %.2f)" % (m, float(sel[0]["ari_vs_tsne"])))
        fig.tight_layout()
        fig.savefig(os.path.join(out, "methods.png"), dpi=120)
        plt.close(fig)
    print("pictures in %s" % out)


if __name__ == "__main__":
    main()
