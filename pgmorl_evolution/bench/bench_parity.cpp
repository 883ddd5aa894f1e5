// Learning parity: the same MOPG task in ours and in the PyTorch reference harness (torch_ref, kept outside
// this repository; the comparison is skipped where it is absent), for several
// seeds, from fresh random policies: MO-Hopper-v2 with weight (0.5, 0.5) and MO-Hopper-v3 with
// (1/3, 1/3, 1/3), 60 iterations, deterministic evaluation after every iteration. MO-Humanoid-v2 with
// (0.5, 0.5) runs only when asked for with --problem (about 23 s per torch iteration here); torch_ref
// has no Humanoid, so its trainer runs through bench/torch_humanoid/mo_humanoid.py, which gives it a
// Humanoid env of its own. Every learner setting (envs, rollout length, discount, evaluation
// episodes, lr decay over T_total) is the paper profile's of config/<problem>.yaml, read with the
// runs' own loader, so the bench learns with what a paper run's tasks learn with; the torch side is
// handed every one of them its command line takes (envs, rollout length, epochs, minibatches,
// discount, GAE lambda, lr, T_total, evaluation episodes) and keeps its own defaults, the
// reference's, for the rest.
// Prints mean and spread over seeds of the scalarised evaluated
// objective w.F at iterations 10, 20, ..., its area under the curve (mean of w.F over all
// iterations), wall time per iteration, and the ratios ours / reference. --csv writes the curves.
// Usage: bench_parity [--seeds N] [--iters N] [--problem NAME] [--no-torch] [--torch-dir DIR] [--csv FILE]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "pgmorl/policy_state.h"
#include "pgmorl_evolution/config.h"
#include "pgmorl_learner/mopg.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

namespace {
using Clock = std::chrono::steady_clock;

struct Run {
  std::vector<double> wf;  // w.F after each iteration
  double sec_per_iter = NAN;
  bool ok = false;
};

double dot(const std::vector<double>& w, const std::vector<double>& f) {
  double s = 0;
  for (size_t i = 0; i < w.size() && i < f.size(); ++i) s += w[i] * f[i];
  return s;
}

// One compared task: the problem, its weight and its learner settings.
struct Task {
  std::string problem;
  std::vector<double> w;
  pgmorl_learner::MopgConfig learner;  // the paper profile of config/<problem>.yaml
  bool on_request = false;             // only with --problem: too slow for the default run
  std::string torch_script;            // empty: torch_ref's own mopg_bench.py
};

Task makeTask(const std::string& problem, std::vector<double> w, bool on_request = false,
              std::string torch_script = "") {
  Task t;
  t.problem = problem;
  t.w = std::move(w);
  t.on_request = on_request;
  t.torch_script = std::move(torch_script);
  t.learner = pgmorl_evolution::loadProblemConfig(std::string(PGMORL_CONFIG_DIR) + "/" +
                                                  pgmorl_sim::fileName(problem) + ".yaml")
                  .run("paper")
                  .learner;
  return t;
}

Run runOurs(const Task& task, int seed, int iters) {
  const std::string& problem = task.problem;
  const std::vector<double>& w = task.w;
  const auto& info = pgmorl_sim::problemInfo(problem);
  const pgmorl_learner::MopgConfig& cfg = task.learner;
  pgmorl::PolicyState st = pgmorl::PolicyState::fresh(pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64},
                                                      static_cast<uint64_t>(seed));
  pgmorl_sim::InProcessSim sim = pgmorl_sim::inProcessSim(problem, cfg.num_envs, static_cast<uint64_t>(seed));
  pgmorl_learner::MopgLearner learner(cfg, st, w, static_cast<uint64_t>(seed), sim.rollout, sim.evaluate);
  Run r;
  const auto t0 = Clock::now();
  for (int j = 0; j < iters; ++j) r.wf.push_back(dot(w, learner.iterate(static_cast<uint32_t>(j)).objectives));
  r.sec_per_iter = std::chrono::duration<double>(Clock::now() - t0).count() / iters;
  r.ok = true;
  return r;
}

// Parses every "objs": [ ... ] and "total_s": x inside "iterations" of torch_ref's JSON.
Run runTorch(const std::string& dir, const std::string& xml, int m, const Task& task, int seed, int iters) {
  const std::vector<double>& w = task.w;
  Run r;
  const std::string json = "/tmp/bench_parity_torch_" + std::to_string(m) + "_" + std::to_string(seed) + ".json";
  std::remove(json.c_str());
  std::ostringstream ws;
  for (size_t i = 0; i < w.size(); ++i) ws << (i ? "," : "") << w[i];
  const pgmorl_learner::MopgConfig& lc = task.learner;
  const std::string script = task.torch_script.empty() ? "mopg_bench.py"
                                                       : "'" + task.torch_script + "' --torch-dir '" + dir +
                                                             "' --eval-episodes " + std::to_string(lc.eval_episodes);
  std::ostringstream hp;  // every setting torch_ref's command line takes, from the same config
  hp << " --num-envs " << lc.num_envs << " --num-steps " << lc.steps_per_env << " --ppo-epoch " << lc.epochs
     << " --num-mini-batch " << lc.minibatches << " --gamma " << lc.gamma << " --gae-lambda " << lc.gae_lambda
     << " --lr " << lc.lr << " --total-iters " << lc.total_iterations;
  const std::string cmd = "cd '" + dir + "' && /usr/bin/python3 " + script + " --xml '" + xml + "' --m " +
                          std::to_string(m) + " --weights " + ws.str() + " --iters " + std::to_string(iters) +
                          " --warmup 0 --raw-steps 0" + hp.str() +
                          " --seed " + std::to_string(seed) + " --json " + json + " > " + json + ".log 2>&1";
  if (std::system(cmd.c_str()) != 0) return r;
  std::ifstream f(json);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string t = ss.str();
  size_t p = t.find("\"iterations\"");
  double total = 0;
  while (p != std::string::npos) {
    const size_t q = t.find("\"objs\"", p);
    if (q == std::string::npos) break;
    const size_t b = t.find('[', q);
    const size_t e = t.find(']', b);
    std::vector<double> objs;
    const char* c = t.c_str() + b + 1;
    const char* end = t.c_str() + e;
    while (c < end) {
      char* nx;
      const double v = std::strtod(c, &nx);
      if (nx == c) {
        ++c;
        continue;
      }
      objs.push_back(v);
      c = nx;
    }
    r.wf.push_back(dot(w, objs));
    p = e;
  }
  for (size_t q = t.find("\"total_s\""); q != std::string::npos; q = t.find("\"total_s\"", q + 1))
    total += std::strtod(t.c_str() + t.find(':', q) + 1, nullptr);
  r.ok = static_cast<int>(r.wf.size()) == iters;
  r.sec_per_iter = total / std::max<size_t>(1, r.wf.size());
  return r;
}

void stats(const std::vector<double>& v, double& mean, double& sd) {
  mean = 0;
  for (double x : v) mean += x;
  mean /= v.size();
  sd = 0;
  for (double x : v) sd += (x - mean) * (x - mean);
  sd = v.size() > 1 ? std::sqrt(sd / (v.size() - 1)) : 0.0;
}
}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  int seeds = 3, iters = 60;
  bool torch = true;
  std::string torch_dir = PGMORL_TORCH_REF_DIR, csv, only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc) seeds = std::atoi(argv[++i]);
    else if (a == "--iters" && i + 1 < argc) iters = std::atoi(argv[++i]);
    else if (a == "--problem" && i + 1 < argc) only = argv[++i];
    else if (a == "--no-torch") torch = false;
    else if (a == "--torch-dir" && i + 1 < argc) torch_dir = argv[++i];
    else if (a == "--csv" && i + 1 < argc) csv = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--seeds N] [--iters N] [--problem NAME] [--no-torch] [--torch-dir DIR] [--csv FILE]\n", argv[0]);
      return 2;
    }
  }
  if (seeds < 1 || iters < 1) {
    std::fprintf(stderr, "bench_parity: --seeds and --iters must be >= 1\n");
    return 2;
  }
  std::vector<Task> tasks;
  try {
    tasks.push_back(makeTask("MO-Hopper-v2", {0.5, 0.5}));
    tasks.push_back(makeTask("MO-Hopper-v3", {1.0 / 3, 1.0 / 3, 1.0 / 3}));
    tasks.push_back(makeTask("MO-Humanoid-v2", {0.5, 0.5}, true, PGMORL_TORCH_HUMANOID_SCRIPT));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_parity: %s\n", e.what());
    return 2;
  }
  bool known = only.empty();
  std::string names;
  for (const Task& task : tasks) {
    known = known || task.problem == only;
    names += (names.empty() ? "" : ", ") + task.problem;
  }
  if (!known) {
    std::fprintf(stderr, "bench_parity: --problem must be one of %s, got '%s'\n", names.c_str(), only.c_str());
    return 2;
  }
  struct stat sb;
  const bool have_torch = torch && stat((torch_dir + "/mopg_bench.py").c_str(), &sb) == 0;
  if (torch && !have_torch) std::printf("# torch_ref not found at %s: ours only\n", torch_dir.c_str());
  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv);
    out << "problem,impl,seed,iteration,wF\n";
  }
  for (const Task& task : tasks) {
    if (only.empty() ? task.on_request : task.problem != only) continue;
    const pgmorl_learner::MopgConfig& lc = task.learner;
    std::printf("# bench_parity %s: %d seeds x %d iterations of %d x %d steps, T_total %d, discount %g, %d eval "
                "episode(s) each iteration (config/%s.yaml, profile paper)\n",
                task.problem.c_str(), seeds, iters, lc.steps_per_env, lc.num_envs, lc.total_iterations, lc.gamma,
                lc.eval_episodes, pgmorl_sim::fileName(task.problem).c_str());
    const auto& info = pgmorl_sim::problemInfo(task.problem);
    const std::string xml = pgmorl_sim::modelPath(info);
    std::vector<Run> ours, ref;
    for (int s = 0; s < seeds; ++s) {
      ours.push_back(runOurs(task, s, iters));
      std::printf("  %s seed %d ours: final w.F %.2f, %.3f s/iter\n", task.problem.c_str(), s, ours.back().wf.back(),
                  ours.back().sec_per_iter);
      if (have_torch) {
        ref.push_back(runTorch(torch_dir, xml, info.obj_dim, task, s, iters));
        if (ref.back().ok)
          std::printf("  %s seed %d torch: final w.F %.2f, %.3f s/iter\n", task.problem.c_str(), s,
                      ref.back().wf.back(), ref.back().sec_per_iter);
        else
          std::printf("  %s seed %d torch FAILED (see /tmp/bench_parity_torch_*.log)\n", task.problem.c_str(), s);
      }
    }
    auto report = [&](const char* name, const std::vector<Run>& runs, double& auc_mean, double& fin_mean, double& spi) {
      std::printf("  %-6s", name);
      for (int it = 10; it <= iters; it += 10) {
        std::vector<double> v;
        for (const Run& r : runs)
          if (r.ok) v.push_back(r.wf[it - 1]);
        double m, sd;
        stats(v, m, sd);
        std::printf("  %8.1f+-%-6.1f", m, sd);
      }
      std::vector<double> aucs, fins, secs;
      for (const Run& r : runs)
        if (r.ok) {
          double a = 0;
          for (double x : r.wf) a += x;
          aucs.push_back(a / r.wf.size());
          fins.push_back(r.wf.back());
          secs.push_back(r.sec_per_iter);
        }
      double sd;
      stats(aucs, auc_mean, sd);
      std::printf("  AUC %8.1f+-%-6.1f", auc_mean, sd);
      double fsd;
      stats(fins, fin_mean, fsd);
      stats(secs, spi, sd);
      std::printf("  %.3f s/iter\n", spi);
    };
    std::printf("\n%s, weight", task.problem.c_str());
    for (double x : task.w) std::printf(" %.3f", x);
    std::printf(": mean+-sd over %d seeds of w.F at iteration", seeds);
    for (int it = 10; it <= iters; it += 10) std::printf(" %d", it);
    std::printf("\n");
    double a1, f1, s1, a2 = NAN, f2 = NAN, s2 = NAN;
    report("ours", ours, a1, f1, s1);
    bool torch_ok = have_torch;
    for (const Run& r : ref) torch_ok = torch_ok && r.ok;
    if (torch_ok) {
      report("torch", ref, a2, f2, s2);
      std::printf("  RATIO ours/torch: AUC %.3f, final %.3f (parity target >= 0.95 each) -> %s; wall per iteration %.2fx faster\n",
                  a1 / a2, f1 / f2, (a1 / a2 >= 0.95 && f1 / f2 >= 0.95) ? "PASS" : "FAIL", s2 / s1);
    }
    if (out.is_open()) {
      for (size_t s = 0; s < ours.size(); ++s)
        for (size_t j = 0; j < ours[s].wf.size(); ++j)
          out << task.problem << ",ours," << s << "," << j + 1 << "," << ours[s].wf[j] << "\n";
      for (size_t s = 0; s < ref.size(); ++s)
        for (size_t j = 0; j < ref[s].wf.size(); ++j)
          out << task.problem << ",torch," << s << "," << j + 1 << "," << ref[s].wf[j] << "\n";
    }
  }
  return 0;
}
