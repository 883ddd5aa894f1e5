#!/usr/bin/python3
"""Drives the authors' own 2-objective prediction-guided selection (morl/population_2d.py of the
public PGMORL repository, github.com/mit-gfx/PGMORL) with exactly the inputs our selection saw in a
run, and compares the tasks both choose.

Usage:
  pgmorl_history <run>/checkpoint.bin HIST_DIR          # our per-stage state and chosen tasks
  scripts/reference_selection_replay.py HIST_DIR REF_REPO [--csv OUT.csv]

REF_REPO is a clone of the authors' repository (not part of pgmorl and not needed by anything
else; without it this script says so and exits 0). Only population_2d.py, opt_graph.py and
utils.py/hypervolume.py are imported; torch, which they import but the selection never uses, is
replaced by an empty stand-in module so that Debian's python3 with numpy/scipy suffices.

For every stage it rebuilds the authors' OptGraph from our graph.csv (same node order, weights and
objectives), their population from our population.csv (same order) and their archive from our
archive.csv, runs their prediction_guided_selection, and prints per stage how many of the chosen
tasks agree with ours (same parent node and weight within 1e-9), and the largest difference of the
predicted objectives. Exit status 0 when every stage agrees, 1 otherwise, 2 on bad input.
"""
import argparse
import csv
import os
import sys
import types


def stub_torch():
    # population_2d imports torch at module level (and calls set_sharing_strategy); the
    # selection itself is numpy/scipy only
    torch = types.ModuleType("torch")
    mp = types.ModuleType("torch.multiprocessing")
    mp.set_sharing_strategy = lambda *_: None
    mp.Process = mp.Queue = mp.Event = object
    optim = types.ModuleType("torch.optim")
    torch.multiprocessing = mp
    torch.optim = optim
    torch.Tensor = lambda x: x
    sys.modules.update({"torch": torch, "torch.multiprocessing": mp, "torch.optim": optim})


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], [list(map(float, r)) for r in rows[1:] if r]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("hist_dir")
    ap.add_argument("ref_repo")
    ap.add_argument("--csv", help="write one row per stage")
    ap.add_argument("--our-predictions", action="store_true",
                    help="feed the authors' candidate generation and greedy selection with our predictions "
                         "(candidates.csv) instead of their fit: isolates the selection from the fit")
    a = ap.parse_args()
    morl = os.path.join(a.ref_repo, "morl")
    if not os.path.isfile(os.path.join(morl, "population_2d.py")):
        print("reference_selection_replay: no %s/population_2d.py: the authors' repository is not here; "
              "skipping the comparison" % morl)
        return 0
    run_txt = os.path.join(a.hist_dir, "run.txt")
    if not os.path.isfile(run_txt):
        print("reference_selection_replay: %s missing (write it with pgmorl_history)" % run_txt, file=sys.stderr)
        return 2
    info = dict(l.split(None, 1) for l in open(run_txt).read().splitlines() if l.strip())
    info = {k: v.strip() for k, v in info.items()}
    if info["algorithm"] != "pgmorl" or int(info["obj_dim"]) != 2:
        print("reference_selection_replay: needs a 2-objective pgmorl run, got %s with %s objectives"
              % (info["algorithm"], info["obj_dim"]), file=sys.stderr)
        return 2

    stub_torch()
    sys.path.insert(0, morl)
    import numpy as np
    import population_2d
    import opt_graph as ref_graph

    class Args:
        pass

    args = Args()
    args.num_tasks = int(info["num_tasks"])
    args.num_weight_candidates = int(info["num_weight_candidates"])
    args.sparsity = float(info["sparsity_alpha"])
    args.obj_num = 2
    args.pbuffer_num = int(info["pbuffer_num"])
    args.pbuffer_size = int(info["pbuffer_size"])

    class Item:  # what the selection reads of a Sample: objs and optgraph_id
        def __init__(self, objs, node):
            self.objs = np.array(objs)
            self.optgraph_id = node

    class Scal:
        def update_weights(self, w):
            self.weights = np.array(w)

    stages = sorted((int(d) for d in os.listdir(a.hist_dir) if d.isdigit()))
    out_rows, all_ok = [], True
    for s in stages:
        d = os.path.join(a.hist_dir, str(s))
        _, tasks = read_csv(os.path.join(d, "tasks.csv"))
        if not tasks:
            continue
        _, graph = read_csv(os.path.join(d, "graph.csv"))
        _, pop = read_csv(os.path.join(d, "population.csv"))
        _, arch = read_csv(os.path.join(d, "archive.csv"))
        g = ref_graph.OptGraph()
        for r in graph:
            g.insert(np.array(r[2:4]), np.array(r[4:6]), int(r[1]))
        population = population_2d.Population(args)
        population.sample_batch = [Item(r[2:4], int(r[1])) for r in pop]
        ep = Args()
        ep.sample_batch = [Item(r[1:3], -1) for r in arch]
        np.seterr(all="ignore")
        if a.our_predictions:
            _, cand = read_csv(os.path.join(d, "candidates.csv"))
            by_node = {}
            for c in cand:
                by_node.setdefault(int(c[1]), []).append(c)

            def ours(_args, _graph, node, weights):
                cs = by_node.get(node, [])
                if len(cs) != len(weights) or any(
                        np.max(np.abs(np.array(c[3:5]) - w / np.sum(w))) > 1e-9 for c, w in zip(cs, weights)):
                    raise RuntimeError("stage %d node %d: candidate weights differ from ours" % (s, node))
                return {"sample_index": node, "predictions": [np.array(c[5:7]) for c in cs]}

            population_2d.predict_hyperbolic = ours
        elites, scals, preds = population.prediction_guided_selection(args, 0, ep, g, Scal())
        ref = [(e.optgraph_id, sc.weights, p) for e, sc, p in zip(elites, scals, preds)]
        ours = [(int(t[2]), np.array(t[4:6]), np.array(t[6:8])) for t in tasks]
        agree = sum(1 for (rn, rw, _), (on, ow, _) in zip(ref, ours) if rn == on and np.max(np.abs(rw - ow)) < 1e-9)
        dpred = max((float(np.max(np.abs(rp - op) / np.maximum(1.0, np.abs(op))))
                     for (_, _, rp), (_, _, op) in zip(ref, ours)), default=0.0)
        ok = agree == len(ours) == len(ref)
        all_ok &= ok
        print("stage %2d: %d/%d tasks agree, largest relative prediction difference %.2e%s"
              % (s, agree, len(ours), dpred, "" if ok else "   <-- differs"))
        if not ok:
            for i, ((rn, rw, rp), (on, ow, op)) in enumerate(zip(ref, ours)):
                print("   task %d: reference node %d w %s pred %s | ours node %d w %s pred %s"
                      % (i, rn, np.round(rw, 4), np.round(rp, 2), on, np.round(ow, 4), np.round(op, 2)))
        out_rows.append((s, agree, len(ours), dpred))
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("stage,tasks_agreeing,tasks,max_rel_prediction_difference\n")
            for r in out_rows:
                f.write("%d,%d,%d,%.3e\n" % r)
    print("reference_selection_replay: %d stages, %s" % (len(out_rows), "all agree" if all_ok else "some differ"))
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())
