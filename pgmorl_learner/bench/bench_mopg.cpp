// Benchmark: env-steps/s of one full MOPG iteration (rollout + update + evaluation) on MO-Hopper-v2
// and MO-Hopper-v3, with a breakdown (mj_step / env stepping, policy forward + sampling, PPO
// update, evaluation), the share of the bare mj_step limit (frame_skip x mj_step on the same model,
// one thread) and, when the PyTorch reference trainer is given (--torch-dir, or the
// PGMORL_TORCH_REF_DIR of the build), the PyTorch reference run in the same
// process session on the same model file, with the ratio ours/torch.
// Usage: bench_mopg [--iters N] [--threads K] [--no-torch] [--torch-dir DIR]
#include <mujoco/mujoco.h>

#include <algorithm>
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
#include "pgmorl/rng.h"
#include "pgmorl_learner/mopg.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"
#include "pgmorl_sim/env.h"

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Bare physics limit: frame_skip x mj_step per env step with random controls, reset
// (mj_resetData + mj_forward) after the hopper termination rule or the 500-step limit. env steps/s.
// gaussian = false: uniform in ctrlrange (the limit as defined since session 1);
// gaussian = true: N(0, 1) clipped to ctrlrange, the action distribution of a fresh policy
// (log-std 0, mean near 0), so the trajectories, and the contact count per step, resemble the rollout's.
double bareLimit(const mjModel* m, int frame_skip, int env_steps, bool gaussian = false) {
  mjData* d = mj_makeData(m);
  mj_resetData(m, d);
  mj_forward(m, d);
  pgmorl::Rng rng(1);
  int len = 0;
  auto t0 = Clock::now();
  for (int s = 0; s < env_steps; ++s) {
    for (int a = 0; a < m->nu; ++a) {
      const double lo = m->actuator_ctrlrange[2 * a], hi = m->actuator_ctrlrange[2 * a + 1];
      d->ctrl[a] = gaussian ? std::min(hi, std::max(lo, rng.normal())) : lo + (hi - lo) * rng.uniform();
    }
    for (int k = 0; k < frame_skip; ++k) mj_step(m, d);
    ++len;
    bool alive = d->qpos[1] > 0.4;
    for (int j = 2; j < 6; ++j) alive = alive && std::abs(d->qpos[j]) < M_PI / 2;
    if (!alive || len >= 500) {
      mj_resetData(m, d);
      mj_forward(m, d);
      len = 0;
    }
  }
  const double sec = since(t0);
  mj_deleteData(d);
  return env_steps / sec;
}

// Crude JSON lookup: the number after "key": that follows `section` in the file text.
double jsonNumber(const std::string& text, const std::string& section, const std::string& key) {
  size_t p = text.find("\"" + section + "\"");
  if (p == std::string::npos) return NAN;
  p = text.find("\"" + key + "\"", p);
  if (p == std::string::npos) return NAN;
  p = text.find(':', p);
  return std::strtod(text.c_str() + p + 1, nullptr);
}

struct Ours {
  double steps_per_s = 0, rollout = 0, physics = 0, policy = 0, update = 0, eval = 0, total = 0;
  double median_total = 0;  // median iteration time [s] (torch_ref reports medians too)
  int eval_len = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Ours runOurs(const std::string& problem, int iters, int threads) {
  const auto& info = pgmorl_sim::problemInfo(problem);
  pgmorl_learner::MopgConfig cfg;  // the reference's settings of both Hopper problems
  cfg.total_iterations = 976;
  pgmorl::PolicyState st =
      pgmorl::PolicyState::fresh(pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64}, 0);
  std::vector<double> w(info.obj_dim, 1.0 / info.obj_dim);
  pgmorl_sim::InProcessSim sim = pgmorl_sim::inProcessSim(problem, cfg.num_envs, 0, threads);
  pgmorl_learner::MopgLearner learner(cfg, st, w, 0, sim.rollout, sim.evaluate);
  learner.iterate(0);  // warm-up (first-touch allocations)
  Ours o;
  sim.session->resetTiming();
  std::vector<double> per_iter;
  for (int j = 1; j <= iters; ++j) {
    const pgmorl_learner::IterationReport r = learner.iterate(j);
    per_iter.push_back(r.rollout_seconds + r.update_seconds + r.eval_seconds);
    o.rollout += r.rollout_seconds;
    o.update += r.update_seconds;
    o.eval += r.eval_seconds;
    o.eval_len += r.eval_lengths[0];
  }
  o.physics = sim.session->timing().physics;
  o.policy = sim.session->timing().policy;
  o.total = o.rollout + o.update + o.eval;
  o.median_total = median(per_iter);
  o.steps_per_s = static_cast<double>(iters) * cfg.steps_per_env * cfg.num_envs / o.total;
  o.rollout /= iters;
  o.update /= iters;
  o.eval /= iters;
  o.physics /= iters;
  o.policy /= iters;
  o.total /= iters;
  o.eval_len /= iters;
  return o;
}
}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  int iters = 3, threads = 1, rounds = 1;
  bool torch = true;
  std::string torch_dir = PGMORL_TORCH_REF_DIR;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--iters" && i + 1 < argc) iters = std::atoi(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (a == "--rounds" && i + 1 < argc) rounds = std::atoi(argv[++i]);
    else if (a == "--no-torch") torch = false;
    else if (a == "--torch-dir" && i + 1 < argc) torch_dir = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--iters N] [--rounds R] [--threads K] [--no-torch] [--torch-dir DIR]\n", argv[0]);
      return 2;
    }
  }
  if (iters < 1 || threads < 1 || rounds < 1) {
    std::fprintf(stderr, "bench_mopg: --iters, --rounds and --threads must be >= 1\n");
    return 2;
  }
  struct stat sb;
  const bool have_torch = torch && stat((torch_dir + "/mopg_bench.py").c_str(), &sb) == 0;
  if (torch && !have_torch) std::printf("# torch_ref not found at %s: skipping the PyTorch comparison\n", torch_dir.c_str());
  std::printf("# bench_mopg: %d round(s) per problem; each: %d timed iterations after 1 warm-up, 2048 x 4 env steps each, "
              "%d rollout thread(s)\n", rounds, iters, threads);
  struct Summary { std::string problem; std::vector<double> ratio, ceiling; };
  std::vector<Summary> summary;
  for (const std::string problem : {"MO-Hopper-v2", "MO-Hopper-v3"}) {
   summary.push_back({problem, {}, {}});
   for (int round = 1; round <= rounds; ++round) {
    const auto& info = pgmorl_sim::problemInfo(problem);
    auto model = pgmorl_sim::loadModel(info);
    // ours and the bare limit are measured before and after the torch run; the means are reported
    // (the machine is shared: this interleaving keeps the comparison fair under changing load)
    const double limit1 = bareLimit(model.get(), info.frame_skip, 40000);
    Ours o = runOurs(problem, iters, threads);
    const double n = 8192.0;
    std::printf("\n%s  round %d/%d  (model %s/%s)\n", problem.c_str(), round, rounds, pgmorl_sim::modelDir().c_str(),
                info.model_file.c_str());
    double t_sps = NAN, t_roll = NAN, t_upd = NAN, t_eval = NAN, t_total = NAN;
    int rc = -1;
    if (have_torch) {
      const std::string xml = pgmorl_sim::modelPath(info);
      const std::string json = "/tmp/bench_mopg_torch_" + std::to_string(info.obj_dim) + ".json";
      std::remove(json.c_str());
      const std::string cmd = "cd '" + torch_dir + "' && /usr/bin/python3 mopg_bench.py --xml '" + xml + "' --m " +
                              std::to_string(info.obj_dim) + " --iters " + std::to_string(iters) +
                              " --raw-steps 0 --json " + json + " > /tmp/bench_mopg_torch.log 2>&1";
      rc = std::system(cmd.c_str());
      std::ifstream f(json);
      std::stringstream ss;
      ss << f.rdbuf();
      t_sps = jsonNumber(ss.str(), "median", "env_steps_per_s");
      t_roll = jsonNumber(ss.str(), "median", "rollout_s");
      t_upd = jsonNumber(ss.str(), "median", "update_s");
      t_eval = jsonNumber(ss.str(), "median", "eval_s");
      t_total = jsonNumber(ss.str(), "median", "total_s");
    }
    const Ours o2 = runOurs(problem, iters, threads);
    const double limit2 = bareLimit(model.get(), info.frame_skip, 40000);
    const double glimit = bareLimit(model.get(), info.frame_skip, 40000, true);
    const double limit = 0.5 * (limit1 + limit2);
    std::printf("  ours before/after torch: %.0f / %.0f env steps/s; bare limit before/after: %.0f / %.0f\n",
                o.steps_per_s, o2.steps_per_s, limit1, limit2);
    o.steps_per_s = 0.5 * (o.steps_per_s + o2.steps_per_s);
    o.rollout = 0.5 * (o.rollout + o2.rollout);
    o.physics = 0.5 * (o.physics + o2.physics);
    o.policy = 0.5 * (o.policy + o2.policy);
    o.update = 0.5 * (o.update + o2.update);
    o.eval = 0.5 * (o.eval + o2.eval);
    o.total = 0.5 * (o.total + o2.total);
    o.median_total = 0.5 * (o.median_total + o2.median_total);
    std::printf("  bare mj_step limit (%d x mj_step, 1 thread): %.0f env steps/s (%.2f us per env step)\n",
                info.frame_skip, limit, 1e6 / limit);
    std::printf("  ours: iteration %.3f s -> %.0f env steps/s = %.1f%% of the bare limit\n", o.total, o.steps_per_s,
                100.0 * o.steps_per_s / limit);
    std::printf("    rollout %.3f s (env stepping %.3f s = %.2f us/step, policy+sampling+normalise %.3f s = %.2f us/step)\n",
                o.rollout, o.physics, 1e6 * o.physics / n, o.policy, 1e6 * o.policy / n);
    std::printf("    update  %.3f s (reward scaling + GAE + 10 epochs x 32 minibatches of 256)\n", o.update);
    std::printf("    eval    %.3f s (1 deterministic episode, mean length %d)\n", o.eval, o.eval_len);
    std::printf("    rollout alone: %.0f env steps/s = %.1f%% of the bare limit\n", n / o.rollout,
                100.0 * n / o.rollout / limit);
    std::printf("  bare limit with N(0,1) controls (a fresh policy's actions, more contacts): %.0f env steps/s (%.2f us);"
                " our env stepping reaches %.1f%% of it\n",
                glimit, 1e6 / glimit, 100.0 * (n / o.physics) / glimit);
    if (have_torch) {
      if (rc != 0 || !std::isfinite(t_sps)) {
        std::printf("  torch_ref failed (rc %d), see /tmp/bench_mopg_torch.log\n", rc);
      } else {
        std::printf("  torch_ref (float64, 1 thread, median): rollout %.3f s, update %.3f s, eval %.3f s -> %.0f env steps/s\n",
                    t_roll, t_upd, t_eval, t_sps);
        const double ratio = t_total / o.median_total;
        // what the ratio would be if everything but our env stepping cost nothing: the physics both sides pay
        const double ceiling = t_total / o.physics;
        std::printf("  RATIO ours/torch: %.2fx (median iteration %.3f s vs %.3f s; means: %.2fx), rollout %.2fx, update "
                    "%.2fx  [%d rollout thread(s) vs 1]\n",
                    ratio, o.median_total, t_total, o.steps_per_s / t_sps, t_roll / o.rollout, t_upd / o.update, threads);
        std::printf("  physics-bound ceiling: torch iteration / our env stepping alone = %.2fx (ours reaches %.0f%% of it)\n",
                    ceiling, 100.0 * ratio / ceiling);
        summary.back().ratio.push_back(ratio);
        summary.back().ceiling.push_back(ceiling);
      }
    }
   }
  }
  if (have_torch) {
    std::printf("\n# summary: RATIO ours/torch per core (median iterations, 1 rollout thread vs 1 torch thread)\n");
    for (const Summary& sm : summary) {
      if (sm.ratio.empty()) continue;
      std::string all;
      for (double r : sm.ratio) all += (all.empty() ? "" : " ") + std::to_string(r).substr(0, 4);
      const double lo = *std::min_element(sm.ratio.begin(), sm.ratio.end());
      std::printf("%-13s rounds %zu: min %.2fx  median %.2fx  max %.2fx  [%s]; ceiling median %.2fx; >= 5x in %d of %zu\n",
                  sm.problem.c_str(), sm.ratio.size(), lo, median(sm.ratio),
                  *std::max_element(sm.ratio.begin(), sm.ratio.end()), all.c_str(), median(sm.ceiling),
                  static_cast<int>(std::count_if(sm.ratio.begin(), sm.ratio.end(), [](double r) { return r >= 5.0; })),
                  sm.ratio.size());
    }
  }
  return 0;
}
