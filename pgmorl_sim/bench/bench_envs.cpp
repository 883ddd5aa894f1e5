// bench_envs: env-steps/s of pgmorl_envs against a bare mj_step loop on the same model with the
// same frame skip, the same action sequence and resets at the same steps (the physical limit).
// Prints one row per problem with both rates and their ratio (target >= 0.9), plus the number
// of heap allocations made inside the timed env steps (target 0).
// Second table: each built-in's C++ class against its declared version (problems/declared/*.yaml)
// on the same model, actions and resets, timed the same interleaved way; ratio = declared / C++
// over all steps (target >= 0.95), the median of the per-chunk ratios (less moved by bursts of
// load from other processes, which hit one side of a chunk pair more than the other), and the
// allocations of the declared env's steps.
// Usage: bench_envs [scale=1.0] [rounds=3] [tables=all|bare|declared]
//   (scale multiplies the steps per round)
#include "pgmorl_sim/declared_problem.h"
#include "pgmorl_sim/env.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <random>
#include <string>
#include <utility>
#include <vector>

static std::atomic<long> g_allocs{0};
void* operator new(std::size_t n) {
  ++g_allocs;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using Clock = std::chrono::steady_clock;

#ifndef PGMORL_SIM_DECLARED_DIR
#define PGMORL_SIM_DECLARED_DIR "problems/declared"
#endif

// Steps per round of a problem, its action sequence (1.2 x the box, so clipping works) and the
// steps after which its episodes end (found by running it once).
struct Workload {
  int steps;
  std::vector<double> actions;
  std::vector<char> reset_after;
};

Workload workload(const pgmorl_sim::ProblemInfo& p, pgmorl_sim::Env& env, double scale) {
  Workload w;
  w.steps = std::max(100, static_cast<int>(scale * (p.name == "MO-Humanoid-v2" ? 600 : 3000)));
  std::mt19937_64 g(17);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  w.actions.resize(static_cast<size_t>(w.steps) * p.act_dim);
  for (int t = 0; t < w.steps; ++t)
    for (int i = 0; i < p.act_dim; ++i) w.actions[t * p.act_dim + i] = u(g) * p.action_high[i];
  w.reset_after.assign(w.steps, 0);
  std::vector<double> obs(p.obs_dim), rew(p.obj_dim);
  env.reset(0, obs.data());
  for (int t = 0; t < w.steps; ++t) {
    auto r = env.step(&w.actions[t * p.act_dim], obs.data(), rew.data());
    if (r.terminated || r.truncated) { w.reset_after[t] = 1; env.reset(t, obs.data()); }
  }
  return w;
}

// The C++ class against the declared version of each built-in, interleaved per chunk of 100 steps.
void declaredTable(double scale, int rounds) {
  const std::pair<const char*, const char*> pairs[] = {
      {"MO-HalfCheetah-v2", "half_cheetah_v2.yaml"}, {"MO-Hopper-v2", "hopper_v2.yaml"},
      {"MO-Hopper-v3", "hopper_v3.yaml"},            {"MO-Swimmer-v2", "swimmer_v2.yaml"},
      {"MO-Ant-v2", "ant_v2.yaml"},                  {"MO-Walker2d-v2", "walker2d_v2.yaml"},
      {"MO-Humanoid-v2", "humanoid_v2.yaml"}};
  std::printf("\n%-18s %7s %13s %13s %7s %7s %7s\n", "declared as", "steps", "C++ [st/s]", "decl [st/s]", "ratio",
              "median", "allocs");
  for (const auto& pr : pairs) {
    const pgmorl_sim::ProblemInfo& p = pgmorl_sim::problemInfo(pr.first);
    const pgmorl_sim::ProblemInfo decl_info =
        pgmorl_sim::loadDeclaredProblem(std::string(PGMORL_SIM_DECLARED_DIR) + "/" + pr.second);
    auto model = pgmorl_sim::loadModel(p);
    auto cpp = pgmorl_sim::makeEnv(p.name, model);
    auto decl = decl_info.create(decl_info, model);  // the same model: both read the same memory
    const Workload w = workload(p, *cpp, scale);
    std::vector<double> obs(p.obs_dim), rew(p.obj_dim);
    auto run = [&](pgmorl_sim::Env& env, int t0, int t1) {
      for (int t = t0; t < t1; ++t) {
        env.step(&w.actions[t * p.act_dim], obs.data(), rew.data());
        if (w.reset_after[t]) env.reset(t, obs.data());
      }
    };
    double time_cpp = 0.0, time_decl = 0.0;
    long allocs = 0;
    const int chunk = 100;
    std::vector<double> chunk_ratios;  // C++ time / declared time of one chunk pair
    for (int round = 0; round < rounds; ++round) {
      cpp->reset(0, obs.data());
      decl->reset(0, obs.data());
      for (int c0 = 0, c = 0; c0 < w.steps; c0 += chunk, ++c) {
        const int c1 = std::min(w.steps, c0 + chunk);
        double pair[2] = {0.0, 0.0};  // C++, declared
        for (int side = 0; side < 2; ++side) {
          const bool first = (side == 0) == (c % 2 == 0);
          const long a0 = g_allocs.load();
          const auto t0 = Clock::now();
          run(first ? *cpp : *decl, c0, c1);
          const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
          pair[first ? 0 : 1] = dt;
          if (first) time_cpp += dt; else { time_decl += dt; allocs += g_allocs.load() - a0; }
        }
        chunk_ratios.push_back(pair[0] / pair[1]);
      }
    }
    const double total = static_cast<double>(w.steps) * rounds;
    const double cpp_rate = total / time_cpp, decl_rate = total / time_decl;
    std::sort(chunk_ratios.begin(), chunk_ratios.end());
    const size_t n = chunk_ratios.size();
    const double median = n % 2 ? chunk_ratios[n / 2] : 0.5 * (chunk_ratios[n / 2 - 1] + chunk_ratios[n / 2]);
    std::printf("%-18s %7d %13.0f %13.0f %7.3f %7.3f %7ld\n", p.name.c_str(), w.steps * rounds, cpp_rate, decl_rate,
                decl_rate / cpp_rate, median, allocs);
    std::fflush(stdout);
  }
}

int main(int argc, char** argv) {
  const double scale = argc > 1 ? std::atof(argv[1]) : 1.0;
  const int rounds = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  const std::string tables = argc > 3 ? argv[3] : "all";
  if (tables != "all" && tables != "bare" && tables != "declared") {
    std::fprintf(stderr, "bench_envs: tables must be all, bare or declared, not '%s'\n", tables.c_str());
    return 2;
  }
  if (tables == "declared") {
    declaredTable(scale, rounds);
    return 0;
  }
  std::printf("%-18s %7s %13s %13s %7s %7s\n", "problem", "steps", "bare [st/s]", "env [st/s]", "ratio", "allocs");
  for (const auto& p : pgmorl_sim::registry()) {
    const int steps = std::max(100, static_cast<int>(scale * (p.name == "MO-Humanoid-v2" ? 600 : 3000)));
    auto model = pgmorl_sim::loadModel(p);
    auto env = pgmorl_sim::makeEnv(p.name, model);
    // action sequence (1.2 x the box, so clipping works) and the env's own reset points
    std::mt19937_64 g(17);
    std::uniform_real_distribution<double> u(-1.2, 1.2);
    std::vector<double> actions(static_cast<size_t>(steps) * p.act_dim);
    for (int t = 0; t < steps; ++t)
      for (int i = 0; i < p.act_dim; ++i) actions[t * p.act_dim + i] = u(g) * p.action_high[i];
    std::vector<char> reset_after(steps, 0);
    std::vector<double> obs(p.obs_dim), rew(p.obj_dim);
    env->reset(0, obs.data());
    for (int t = 0; t < steps; ++t) {
      auto r = env->step(&actions[t * p.act_dim], obs.data(), rew.data());
      if (r.terminated || r.truncated) { reset_after[t] = 1; env->reset(t, obs.data()); }
    }
    const mjModel* m = model.get();
    mjData* d = mj_makeData(m);
    const bool clip = p.name != "MO-Humanoid-v2";
    // bare loop and env run the same trajectory side by side in chunks of 100 env steps, the
    // order alternating per chunk, so both see the same load from other processes
    auto bareSteps = [&](int t0, int t1) {
      for (int t = t0; t < t1; ++t) {
        const double* a = &actions[t * p.act_dim];
        for (int i = 0; i < p.act_dim; ++i)
          d->ctrl[i] = clip ? std::min(std::max(a[i], p.action_low[i]), p.action_high[i]) : a[i];
        for (int k = 0; k < p.frame_skip; ++k) mj_step(m, d);
        if (reset_after[t]) { mj_resetData(m, d); mj_forward(m, d); }
      }
    };
    auto envSteps = [&](int t0, int t1) {
      for (int t = t0; t < t1; ++t) {
        env->step(&actions[t * p.act_dim], obs.data(), rew.data());
        if (reset_after[t]) env->reset(t, obs.data());
      }
    };
    double time_bare = 0.0, time_env = 0.0;
    long allocs = 0;
    const int chunk = 100;
    for (int round = 0; round < rounds; ++round) {
      mj_resetData(m, d);
      mj_forward(m, d);
      env->reset(0, obs.data());
      for (int c0 = 0, c = 0; c0 < steps; c0 += chunk, ++c) {
        const int c1 = std::min(steps, c0 + chunk);
        for (int side = 0; side < 2; ++side) {
          const bool bare = (side == 0) == (c % 2 == 0);
          const long a0 = g_allocs.load();
          const auto t0 = Clock::now();
          if (bare) bareSteps(c0, c1); else envSteps(c0, c1);
          const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
          if (bare) time_bare += dt; else { time_env += dt; allocs += g_allocs.load() - a0; }
        }
      }
    }
    const double total = static_cast<double>(steps) * rounds;
    const double bare_rate = total / time_bare, env_rate = total / time_env;
    mj_deleteData(d);
    std::printf("%-18s %7d %13.0f %13.0f %7.3f %7ld\n", p.name.c_str(), steps * rounds, bare_rate, env_rate,
                env_rate / bare_rate, allocs);
    std::fflush(stdout);
  }
  if (tables == "all") declaredTable(scale, rounds);
  return 0;
}
