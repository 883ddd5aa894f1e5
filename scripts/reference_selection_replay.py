#!/usr/bin/python3
"""Drives the authors' own prediction-guided selection (morl/population_2d.py, or population_3d.py
for three objectives, of the public PGMORL repository, github.com/mit-gfx/PGMORL) with exactly the
inputs our selection saw in a run, and compares the tasks both choose.

Usage:
  pgmorl_history <run>/checkpoint.bin HIST_DIR          # our per-stage state and chosen tasks
  scripts/reference_selection_replay.py HIST_DIR REF_REPO [--csv OUT.csv] [--our-predictions]
                                        [--stages A-B] [--fits FITS.txt]
  bench_fit_agreement FITS.txt                          # our fit on every data set their fit saw

REF_REPO is a clone of the authors' repository (not part of pgmorl and not needed by anything
else; without it this script says so and exits 0). Only population_2d.py / population_3d.py,
opt_graph.py and utils.py/hypervolume.py are imported; torch, which they import but the selection
never uses, is replaced by an empty stand-in module so that Debian's python3 with numpy/scipy
suffices.

For every stage it rebuilds the authors' OptGraph from our graph.csv (same node order, weights and
objectives), their population from our population.csv (same order) and their archive from our
archive.csv, runs their prediction_guided_selection, and prints per stage how many of the chosen
tasks agree with ours (same parent node and weight within 1e-9), and the largest difference of the
predicted objectives. Exit status 0 when every stage agrees, 1 otherwise, 2 on bad input.

Three objectives: the authors' code draws each member's candidate weights by shuffling a simplex
grid with numpy's global random generator, ours with the run's own stream, so the two cannot draw
alike. The replay therefore hands their code our draw: numpy's shuffle is replaced, for the call
of each population member, by the order that puts our candidate weights (candidates.csv) first;
their own filters (centre weight, angle below pi/4, already tried weights, at most K) then run
unchanged and must end with our candidates, or the stage is reported as differing. Their parallel
scoring (one process per candidate) is replaced by their serial function of the same arithmetic.
Their 3-D hypervolume is pure Python: a stage of a paper-budget MO-Hopper-v3 run takes minutes
to hours, hence --stages.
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
    ap.add_argument("--stages", help="only these stages, e.g. 0-2 or 5")
    ap.add_argument("--fits", help="write every least_squares call of their prediction model (stage node objective "
                                   "n cost A a b c, then the n weights, improvements and importances) for "
                                   "bench_fit_agreement")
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
    m = int(info["obj_dim"])
    if info["algorithm"] != "pgmorl" or m not in (2, 3):
        print("reference_selection_replay: needs a 2- or 3-objective pgmorl run, got %s with %s objectives"
              % (info["algorithm"], info["obj_dim"]), file=sys.stderr)
        return 2
    if m == 3 and "delta_weight" not in info:
        print("reference_selection_replay: %s lacks delta_weight (write it again with this pgmorl_history)"
              % run_txt, file=sys.stderr)
        return 2
    first, last = 0, 10 ** 9
    if a.stages:
        try:
            parts = a.stages.split("-")
            first, last = int(parts[0]), int(parts[-1])
        except ValueError:
            print("reference_selection_replay: --stages wants A-B or A, got %r" % a.stages, file=sys.stderr)
            return 2

    if a.fits and a.our_predictions:
        print("reference_selection_replay: --fits records their fit, which --our-predictions does not run",
              file=sys.stderr)
        return 2
    stub_torch()
    sys.path.insert(0, morl)
    import numpy as np
    import opt_graph as ref_graph
    if m == 2:
        import population_2d as population_mod
    else:
        import population_3d as population_mod
        import utils as ref_utils
        # their per-candidate processes, replaced by their serial scoring of the same arithmetic
        population_mod.Population.evaluate_hypervolume_sparsity_parallel = (
            lambda self, _args, cands, mask, ep_objs: self.evaluate_hypervolume_sparsity(cands, mask, ep_objs))

    class Args:
        pass

    args = Args()
    args.num_tasks = int(info["num_tasks"])
    args.num_weight_candidates = int(info["num_weight_candidates"])
    args.sparsity = float(info["sparsity_alpha"])
    args.obj_num = m
    args.num_processes = 1
    if m == 3:
        args.delta_weight = float(info["delta_weight"])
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
    stages = [s for s in stages if first <= s <= last]
    out_rows, all_ok = [], True
    real_shuffle = np.random.shuffle
    real_predict = population_mod.predict_hyperbolic
    fits_out = open(a.fits, "w") if a.fits else None
    fit_at = {}
    if fits_out:
        real_ls = population_mod.least_squares

        def recording_ls(fun, p0, **kw):
            # their residual function weighs by the importances through its closure variable w
            res = real_ls(fun, p0, **kw)
            x, y = kw["args"]
            w = dict(zip(fun.__code__.co_freevars, (c.cell_contents for c in fun.__closure__)))["w"]
            fits_out.write("%d %d %d %d %s\n" % (fit_at["stage"], fit_at["node"], fit_at["objective"], len(x), " ".join(
                "%.17g" % v for v in [res.cost] + list(res.x) + list(x) + list(y) + list(w))))
            fit_at["objective"] += 1
            return res

        population_mod.least_squares = recording_ls

        def recorded_predict(_args, _graph, node, weights):
            fit_at.update(node=node, objective=0)
            return real_predict(_args, _graph, node, weights)
    for s in stages:
        d = os.path.join(a.hist_dir, str(s))
        fit_at["stage"] = s
        _, tasks = read_csv(os.path.join(d, "tasks.csv"))
        if not tasks:
            continue
        _, graph = read_csv(os.path.join(d, "graph.csv"))
        _, pop = read_csv(os.path.join(d, "population.csv"))
        _, arch = read_csv(os.path.join(d, "archive.csv"))
        g = ref_graph.OptGraph()
        for r in graph:
            g.insert(np.array(r[2:2 + m]), np.array(r[2 + m:2 + 2 * m]), int(r[1]))
        population = population_mod.Population(args)
        population.sample_batch = [Item(r[2:2 + m], int(r[1])) for r in pop]
        ep = Args()
        ep.sample_batch = [Item(r[1:1 + m], -1) for r in arch]
        np.seterr(all="ignore")
        cand = []
        if a.our_predictions or m == 3:
            cand_path = os.path.join(d, "candidates.csv")
            if not os.path.isfile(cand_path):
                print("reference_selection_replay: %s missing (write it with this pgmorl_history)" % cand_path,
                      file=sys.stderr)
                return 2
            _, cand = read_csv(cand_path)
        by_node, by_member = {}, {}
        for c in cand:
            by_node.setdefault(int(c[1]), []).append(c)
            by_member.setdefault(int(c[0]), []).append(c)
        mismatch = []

        def same_weights(node, weights):
            cs = by_node.get(node, [])
            return len(cs) == len(weights) and all(
                np.max(np.abs(np.array(c[3:3 + m]) - w / np.sum(w))) <= 1e-9 for c, w in zip(cs, weights))

        def ours(_args, _graph, node, weights):
            if not same_weights(node, weights):
                raise RuntimeError("stage %d node %d: candidate weights differ from ours" % (s, node))
            return {"sample_index": node, "predictions": [np.array(c[3 + m:3 + 2 * m]) for c in by_node[node]]}

        theirs = recorded_predict if fits_out else real_predict

        def theirs_checked(_args, _graph, node, weights):
            if not same_weights(node, weights):
                mismatch.append(node)
            return theirs(_args, _graph, node, weights)

        if m == 3:
            grid = []
            ref_utils.generate_weights_batch_dfs(0, m, 0.0, 1.0, args.delta_weight / 2.0, [], grid)
            grid = [np.array(w) for w in grid]
            calls = [0]

            def our_draw(arr):
                member = calls[0]
                calls[0] += 1
                order = []
                for c in by_member.get(member, []):
                    w = np.array(c[3:3 + m])
                    for j, gw in enumerate(grid):
                        if j not in order and np.max(np.abs(gw - w)) < 1e-9:
                            order.append(j)
                            break
                arr[:] = order + [j for j in range(len(arr)) if j not in order]

            np.random.shuffle = our_draw
        population_mod.predict_hyperbolic = ours if a.our_predictions else (theirs_checked if m == 3 else theirs)
        try:
            elites, scals, preds = population.prediction_guided_selection(args, 0, ep, g, Scal())
        finally:
            np.random.shuffle = real_shuffle
            population_mod.predict_hyperbolic = real_predict
        if mismatch:
            print("stage %2d: their filters took other candidate weights than ours for nodes %s"
                  % (s, sorted(set(mismatch))))
        ref = [(e.optgraph_id, sc.weights, p) for e, sc, p in zip(elites, scals, preds)]
        ours = [(int(t[2]), np.array(t[4:4 + m]), np.array(t[4 + m:4 + 2 * m])) for t in tasks]
        agree = sum(1 for (rn, rw, _), (on, ow, _) in zip(ref, ours) if rn == on and np.max(np.abs(rw - ow)) < 1e-9)
        dpred = max((float(np.max(np.abs(rp - op) / np.maximum(1.0, np.abs(op))))
                     for (_, _, rp), (_, _, op) in zip(ref, ours)), default=0.0)
        ok = agree == len(ours) == len(ref) and not mismatch
        all_ok &= ok
        print("stage %2d: %d/%d tasks agree, largest relative prediction difference %.2e%s"
              % (s, agree, len(ours), dpred, "" if ok else "   <-- differs"))
        if not ok:
            for i, ((rn, rw, rp), (on, ow, op)) in enumerate(zip(ref, ours)):
                print("   task %d: reference node %d w %s pred %s | ours node %d w %s pred %s"
                      % (i, rn, np.round(rw, 4), np.round(rp, 2), on, np.round(ow, 4), np.round(op, 2)))
        out_rows.append((s, agree, len(ours), dpred))
    if fits_out:
        fits_out.close()
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("stage,tasks_agreeing,tasks,max_rel_prediction_difference\n")
            for r in out_rows:
                f.write("%d,%d,%d,%.3e\n" % r)
    print("reference_selection_replay: %d stages, %s" % (len(out_rows), "all agree" if all_ok else "some differ"))
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())
