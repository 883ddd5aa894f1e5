// bench_envs: env-steps/s of pgmorl_envs against a bare mj_step loop on the same model with the
// same frame skip, the same action sequence and resets at the same steps (the physical limit).
// Prints one row per problem with both rates and their ratio (target >= 0.9), plus the number
// of heap allocations made inside the timed env steps (target 0).
// Usage: bench_envs [scale=1.0] [rounds=3]   (scale multiplies the steps per round)
#include "pgmorl_sim/env.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <random>
#include <string>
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

int main(int argc, char** argv) {
  const double scale = argc > 1 ? std::atof(argv[1]) : 1.0;
  const int rounds = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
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
  return 0;
}
