#!/usr/bin/python3
"""Turns a bag recorded by the evolution node into pictures and CSV files.

Usage: scripts/pgmorl_plot_bag.py RUN.bag [-o OUTDIR] [--topic /pgmorl/pareto_front]

Reads every pgmorl_msgs/ParetoFront on the topic (the last one per generation counts) and writes to
OUTDIR (default: RUN_plots next to the bag):
  points.csv        every point of every generation: generation, policy_id, produced_in (generation
                    that produced the policy), the m objectives, the m weight entries
  generations.csv   per generation: total_env_steps, points, hypervolume, sparsity
  front.png         final front: 2-D scatter (m = 2) or 3-D scatter (m = 3), coloured by the generation
                    that produced each point
  front_ternary.png (m = 3) barycentric view of the min-max normalised objectives of the final front
  hv_sparsity.png   hypervolume and sparsity per generation
An unindexed bag (RUN.bag.active left by a crash) is copied into OUTDIR and reindexed there (the
original is left untouched), with a message. Bad input (missing file, not a bag, no fronts) prints
a message naming the problem and exits with status 2.
"""
import argparse
import csv
import os
import shutil
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

EXIT_BAD_INPUT = 2


def fail(msg):
    print("pgmorl_plot_bag: error: " + msg, file=sys.stderr)
    sys.exit(EXIT_BAD_INPUT)


def open_bag(path, outdir):
    """Opens the bag for reading; an unindexed one is copied to outdir and reindexed there."""
    import rosbag
    try:
        return rosbag.Bag(path, "r"), path
    except rosbag.ROSBagUnindexedException:
        pass
    except (rosbag.ROSBagException, OSError, ValueError) as e:
        fail("%s is not a readable bag: %s" % (path, e))
    base = os.path.basename(path)
    if base.endswith(".active"):
        base = base[: -len(".active")]
    stem = base[:-4] if base.endswith(".bag") else base
    fixed = os.path.join(outdir, stem + ".reindexed.bag")
    print("pgmorl_plot_bag: %s is unindexed (its recording was not closed, e.g. after a crash); "
          "reindexing a copy as %s (rosbag reindex)" % (path, fixed))
    shutil.copyfile(path, fixed)
    try:
        with rosbag.Bag(fixed, "a", allow_unindexed=True) as b:
            for _ in b.reindex():
                pass
        bag = rosbag.Bag(fixed, "r")
    except (rosbag.ROSBagException, OSError, ValueError) as e:
        fail("could not reindex %s: %s" % (path, e))
    print("pgmorl_plot_bag: recovered %d messages from %s" % (bag.get_message_count(), path))
    return bag, fixed


def read_fronts(bag, path, topic):
    info = bag.get_type_and_topic_info()
    if topic not in info.topics:
        fail("%s has no topic %s (topics: %s)" % (path, topic, ", ".join(sorted(info.topics)) or "none"))
    if info.topics[topic].msg_type != "pgmorl_msgs/ParetoFront":
        fail("topic %s in %s has type %s, expected pgmorl_msgs/ParetoFront"
             % (topic, path, info.topics[topic].msg_type))
    by_gen = {}
    for _, msg, _ in bag.read_messages(topics=[topic]):
        by_gen[msg.generation] = msg  # a re-published generation: the last one counts
    if not by_gen:
        fail("%s has no messages on %s" % (path, topic))
    fronts = [by_gen[g] for g in sorted(by_gen)]
    m = len(fronts[-1].objective_names)
    for f in fronts:
        if len(f.objective_names) != m:
            fail("generation %d names %d objectives, the last one %d" % (f.generation, len(f.objective_names), m))
        for p in f.points:
            if len(p.objectives) != m or len(p.weight) != m:
                fail("policy %d of generation %d has %d objectives and %d weights, expected %d"
                     % (p.policy_id, f.generation, len(p.objectives), len(p.weight), m))
    return fronts, m


def column(name):
    return "".join(c if c.isalnum() else "_" for c in name.strip()).strip("_") or "objective"


def write_csv(fronts, outdir):
    names = [column(n) for n in fronts[-1].objective_names]
    with open(os.path.join(outdir, "points.csv"), "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["generation", "policy_id", "produced_in"] + names + ["weight_" + n for n in names])
        for f in fronts:
            for p in f.points:
                w.writerow([f.generation, p.policy_id, p.generation] + [repr(float(x)) for x in p.objectives]
                           + [repr(float(x)) for x in p.weight])
    with open(os.path.join(outdir, "generations.csv"), "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["generation", "total_env_steps", "points", "hypervolume", "sparsity"])
        for f in fronts:
            w.writerow([f.generation, f.total_env_steps, len(f.points), repr(float(f.hypervolume)),
                        repr(float(f.sparsity))])


def plot_front(front, m, outdir):
    obj = np.array([p.objectives for p in front.points], dtype=float).reshape(-1, m)
    gen = np.array([p.generation for p in front.points], dtype=float)
    names = list(front.objective_names)
    vmax = max(1, front.num_generations)
    title = "%s %s, generation %d: %d points, HV %.4g" % (front.problem, front.algorithm, front.generation,
                                                         len(front.points), front.hypervolume)
    fig = plt.figure(figsize=(6.4, 5.2))
    if m == 3:
        ax = fig.add_subplot(projection="3d")
        sc = ax.scatter(obj[:, 0], obj[:, 1], obj[:, 2], c=gen, cmap="viridis", vmin=0, vmax=vmax, s=18)
        ax.set_zlabel(names[2])
    else:
        ax = fig.add_subplot()
        sc = ax.scatter(obj[:, 0], obj[:, 1], c=gen, cmap="viridis", vmin=0, vmax=vmax, s=18)
        ax.grid(alpha=0.3)
    ax.set_xlabel(names[0])
    ax.set_ylabel(names[1])
    ax.set_title(title, fontsize=9)
    fig.colorbar(sc, ax=ax, label="generation produced", shrink=0.8, pad=0.12 if m == 3 else 0.05)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "front.png"), dpi=110)
    plt.close(fig)
    if m != 3:
        return
    # barycentric view: min-max normalise each objective over the front, divide by the sum
    lo, hi = obj.min(axis=0), obj.max(axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    z = (obj - lo) / span
    s = z.sum(axis=1, keepdims=True)
    bary = np.where(s > 0, z / np.where(s > 0, s, 1.0), 1.0 / 3.0)
    corners = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, np.sqrt(3.0) / 2.0]])
    xy = bary @ corners
    fig, ax = plt.subplots(figsize=(6.0, 5.4))
    ax.plot(*np.vstack([corners, corners[:1]]).T, color="0.4", lw=1)
    for c, n, off in zip(corners, names, [(-0.02, -0.05), (0.02, -0.05), (0.0, 0.03)]):
        ax.text(c[0] + off[0], c[1] + off[1], n, ha="center", fontsize=9)
    sc = ax.scatter(xy[:, 0], xy[:, 1], c=gen, cmap="viridis", vmin=0, vmax=vmax, s=18)
    fig.colorbar(sc, ax=ax, label="generation produced", shrink=0.8)
    ax.set_xlim(-0.2, 1.2)
    ax.set_ylim(-0.12, 0.95)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title("normalised objectives (barycentric)\n" + title, fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "front_ternary.png"), dpi=110)
    plt.close(fig)


def plot_stats(fronts, outdir):
    g = [f.generation for f in fronts]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.4, 5.6), sharex=True)
    a1.plot(g, [f.hypervolume for f in fronts], "o-")
    a1.set_ylabel("hypervolume")
    a1.grid(alpha=0.3)
    a2.plot(g, [f.sparsity for f in fronts], "o-", color="tab:orange")
    a2.set_ylabel("sparsity")
    a2.set_xlabel("generation (0 = warm-up)")
    a2.grid(alpha=0.3)
    a1.set_title("%s %s" % (fronts[-1].problem, fronts[-1].algorithm), fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "hv_sparsity.png"), dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description="PGMORL bag -> front/HV/sparsity pictures + CSV of every point")
    ap.add_argument("bag", help="bag recorded by the evolution node (x.bag, or x.bag.active after a crash)")
    ap.add_argument("-o", "--outdir", help="output folder (default: <bag>_plots)")
    ap.add_argument("--topic", default="/pgmorl/pareto_front", help="ParetoFront topic")
    a = ap.parse_args(argv)
    path = a.bag
    if not os.path.isfile(path):
        if os.path.isfile(path + ".active"):
            print("pgmorl_plot_bag: %s does not exist, using %s.active" % (path, path))
            path += ".active"
        else:
            fail("bag file %s does not exist" % path)
    outdir = a.outdir
    if not outdir:
        stem = path[: -len(".active")] if path.endswith(".active") else path
        outdir = (stem[:-4] if stem.endswith(".bag") else stem) + "_plots"
    try:
        os.makedirs(outdir, exist_ok=True)
    except OSError as e:
        fail("cannot create output folder %s: %s" % (outdir, e))
    bag, used = open_bag(path, outdir)
    with bag:
        fronts, m = read_fronts(bag, used, a.topic)
    if m < 2 or m > 3:
        fail("fronts have %d objectives; only 2 or 3 can be plotted" % m)
    write_csv(fronts, outdir)
    plot_front(fronts[-1], m, outdir)
    plot_stats(fronts, outdir)
    print("pgmorl_plot_bag: %d generations, %d points in the final front -> %s"
          % (len(fronts), len(fronts[-1].points), outdir))
    return 0


if __name__ == "__main__":
    sys.exit(main())
