// Benchmark: PGMORL task-selection time per generation against RL time per generation on
// MO-Hopper-v3 (supplement A.3: selection should be negligible), measured in one run.
// RL: real MopgLearner iterations (MuJoCo rollout + PPO update + evaluation) of one task, times
// update_iter (40) per task; the 15 tasks of a generation run in parallel on n learners, so the
// generation's RL wall time is 40 x t_iter x ceil(15 / learners).
// Selection: Evolution::finishStage (archive + population update, one prediction fit per member,
// K = 7 candidates each, greedy HV - 1e6 S over 15 picks) on a state grown by a synthetic learner
// over the Hopper-v3 schedule until the population is full (sphere-octant front, radius 1000);
// the greedy step by the reference path and by the fast path on copies of the same state, with
// the chosen tasks compared (exit status 1 if they differ).
// Usage: bench_selection [--iters N (RL iterations timed, default 2)] [--generations G (default 3)]
//        [--tasks N (tasks per generation, i.e. learners at work; a warm-up grid size: 15, 21, ..., 66,
//        ..., 253; default the config's 15, delta 1/4)]
//        [--no-reference (skip the reference greedy path, which grows fast with N)]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "pgmorl/policy_state.h"
#include "pgmorl_evolution/config.h"
#include "pgmorl_evolution/evolution.h"
#include "pgmorl_evolution/selector.h"
#include "pgmorl_learner/mopg.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
// CPU time of the calling thread [s]: on a shared machine the one-thread selection's own cost
double threadCpu() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Synthetic learner: one iteration moves F a fraction towards 1000 w/|w| plus noise.
struct FakeLearner {
  std::map<int64_t, pgmorl::Objectives> store;
  int64_t next = 0;
  std::mt19937_64 gen{1};
  int64_t fresh(const pgmorl::Objectives& f) {
    store[next] = f;
    return next++;
  }
  std::vector<pgmorl_evolution::Snapshot> train(const pgmorl_evolution::Task& t) {
    std::normal_distribution<double> noise(0.0, 5.0);
    pgmorl::Objectives f = store.at(t.parent_policy);
    double n = 0;
    for (double w : t.weight) n += w * w;
    n = std::sqrt(n);
    std::vector<pgmorl_evolution::Snapshot> out;
    for (int i = 0; i < t.iterations; ++i) {
      for (std::size_t k = 0; k < f.size(); ++k) {
        f[k] += 0.02 * (1000.0 * t.weight[k] / n - f[k]) + noise(gen);
        f[k] = std::max(f[k], 1.0);
      }
      out.push_back({fresh(f), f});
    }
    return out;
  }
};

}  // namespace

int main(int argc, char** argv) {
  int rl_iters = 2, gens = 3, num_tasks = 0;
  bool with_reference = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-reference")) {
      with_reference = false;
      continue;
    }
    if (i + 1 >= argc) break;
    if (!std::strcmp(argv[i], "--iters")) rl_iters = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--generations")) gens = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--tasks")) num_tasks = std::atoi(argv[++i]);
  }
  if (rl_iters < 1 || gens < 1 || num_tasks < 0 || num_tasks > 1024) {
    std::fprintf(stderr, "bench_selection: --iters and --generations must be >= 1, --tasks in 1..1024\n");
    return 2;
  }
  const std::string problem = "MO-Hopper-v3";
  // the paper's budget of config/hopper_v3.yaml
  const pgmorl_evolution::RunConfig run =
      pgmorl_evolution::loadProblemConfig(std::string(PGMORL_CONFIG_DIR) + "/hopper_v3.yaml").run("paper");
  const auto schedule = run.evolution.schedule;

  // ---- RL: real MOPG iterations of one task ----
  const auto& info = pgmorl_sim::problemInfo(problem);
  const pgmorl_learner::MopgConfig mcfg = run.learner;
  pgmorl::PolicyState st =
      pgmorl::PolicyState::fresh(pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64}, 0);
  pgmorl_sim::InProcessSim sim = pgmorl_sim::inProcessSim(problem, mcfg.num_envs, 0);
  pgmorl_learner::MopgLearner learner(mcfg, st, std::vector<double>(3, 1.0 / 3.0), 0, sim.rollout, sim.evaluate);
  learner.iterate(0);  // first-touch allocations
  const auto t0 = Clock::now();
  for (int j = 1; j <= rl_iters; ++j) learner.iterate(j);
  const double t_iter = since(t0) / rl_iters;

  // ---- selection on a grown Hopper-v3 state ----
  auto cfg = run.evolution;
  cfg.algorithm = pgmorl_evolution::Algorithm::kPgmorl;
  cfg.seed = 0;
  if (num_tasks > 0) {
    // 3 objectives: the warm-up grid with step 1/k has (k + 1)(k + 2) / 2 weights, one task each
    int k = 1;
    while ((k + 1) * (k + 2) / 2 < num_tasks) ++k;
    if ((k + 1) * (k + 2) / 2 != num_tasks) {
      std::fprintf(stderr, "bench_selection: --tasks %d is no warm-up grid size of 3 objectives (%d or %d)\n",
                   num_tasks, k * (k + 1) / 2, (k + 1) * (k + 2) / 2);
      return 2;
    }
    cfg.num_tasks = num_tasks;
    cfg.delta_weight = 1.0 / k;
  }
  pgmorl_evolution::Evolution evo(cfg);
  FakeLearner fake;
  std::vector<int64_t> roots;
  pgmorl::Front rf;
  std::mt19937_64 g(2);
  std::uniform_real_distribution<double> u(5.0, 20.0);
  for (int k = 0; k < cfg.num_tasks; ++k) {
    rf.push_back({u(g), u(g), u(g)});
    roots.push_back(fake.fresh(rf.back()));
  }
  auto tasks = evo.start(roots, rf);
  std::printf("MO-Hopper-v3 task selection vs RL per generation (n = %d tasks, K = %d, alpha = %g)\n",
              cfg.num_tasks, cfg.num_weight_candidates, cfg.sparsity_alpha);
  std::printf("RL: %.3f s per MOPG iteration (%d timed, %d env steps each, 1 thread), %d iterations per task "
              "per generation\n",
              t_iter, rl_iters, mcfg.steps_per_env * mcfg.num_envs, schedule.update_iter);
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  std::printf("select: finishStage on copies of the same state: reference greedy (1 thread), fast greedy "
              "(1 thread), fast greedy (%u threads); same tasks checked\n", hw);
  std::printf("%5s %7s %5s %6s %5s %9s %9s %9s %8s %9s %9s %9s %7s %6s %9s %9s\n", "stage", "archive", "pop",
              "scored", "tasks", "fits [s]", "ref g [s]", "fast g[s]", "speedup", "sel 1t[s]", "cpu 1t[s]", "sel Nt[s]",
              "contrib", "exact", "RL n [s]", "sel/RL n");
  double worst_ratio = 0.0, worst_ref_ratio = 0.0;
  bool all_same = true;
  for (int stage = 0; !tasks.empty() && stage < 1 + gens + 2; ++stage) {
    std::vector<std::vector<pgmorl_evolution::Snapshot>> res;
    for (const auto& t : tasks) res.push_back(fake.train(t));
    if (stage < 2) {  // let the population fill first
      tasks = evo.finishStage(res);
      continue;
    }
    pgmorl_evolution::Evolution reference = evo;  // same state, straightforward greedy path
    reference.setSelectionThreads(1);
    reference.setSelector(pgmorl_evolution::makeReferencePgmorlSelector());
    auto s0 = Clock::now();
    std::vector<pgmorl_evolution::Task> tasks_ref;
    if (with_reference) tasks_ref = reference.finishStage(res);
    const double sel_ref = with_reference ? since(s0) : 0.0;
    pgmorl_evolution::Evolution single = evo;  // same state, fast path on one thread
    single.setSelectionThreads(1);
    s0 = Clock::now();
    const double c0 = threadCpu();
    const auto tasks1 = single.finishStage(res);
    const double sel1 = since(s0), cpu1 = threadCpu() - c0;
    if (!with_reference) tasks_ref = tasks1;
    evo.setSelectionThreads(0);
    s0 = Clock::now();
    tasks = evo.finishStage(res);
    const double sel = since(s0);
    auto sameTasks = [](const std::vector<pgmorl_evolution::Task>& a, const std::vector<pgmorl_evolution::Task>& b) {
      bool same = a.size() == b.size();
      for (std::size_t i = 0; same && i < a.size(); ++i) {
        same = a[i].parent_policy == b[i].parent_policy && a[i].weight == b[i].weight &&
               a[i].prediction == b[i].prediction;
      }
      return same;
    };
    if (!sameTasks(tasks_ref, tasks1) || !sameTasks(tasks_ref, tasks)) {
      std::printf("  (stage %d: the fast path chose different tasks than the reference!)\n", stage);
      all_same = false;
    }
    const double g_ref = with_reference ? reference.lastGreedySeconds() : 0.0, g_fast = single.lastGreedySeconds();
    const auto& st = single.lastGreedyStats();
    const double rl15 = schedule.update_iter * t_iter;  // n learners, one task each
    worst_ratio = std::max(worst_ratio, sel1 / rl15);
    worst_ref_ratio = std::max(worst_ref_ratio, sel_ref / rl15);
    std::printf("%5d %7zu %5zu %6ld %5zu %9.3f %9.3f %9.4f %7.0fx %9.3f %9.3f %9.3f %7ld %6ld %9.1f %8.2f%%\n", stage,
                evo.archive().size(), evo.population().size(), st.scored, tasks.size(), sel1 - g_fast, g_ref,
                g_fast, g_ref / std::max(g_fast, 1e-9), sel1, cpu1, sel, st.contributions, st.exact, rl15,
                100.0 * sel1 / rl15);
  }
  std::printf("same tasks as the reference path in every stage: %s\n",
              !with_reference ? "not checked (--no-reference)" : all_same ? "yes" : "NO");
  char ref_ratio[32] = "not run";
  if (with_reference) std::snprintf(ref_ratio, sizeof ref_ratio, "%.2f%%", 100.0 * worst_ref_ratio);
  std::printf("worst selection (fast, 1 thread) / RL per generation with %d learners = %.2f%% (reference path "
              "%s); with 2 learners divide by %g\n",
              cfg.num_tasks, 100.0 * worst_ratio, ref_ratio, std::ceil(cfg.num_tasks / 2.0));
  return all_same ? 0 : 1;
}
