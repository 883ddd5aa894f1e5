// bench_contact_pairs: env steps/s of every problem with the shipped models (generated explicit
// contact pairs, collision="predefined": no broad phase) against the same files with MuJoCo's dynamic
// collision detection (the generated block removed), measured side by side: the same action sequence
// (N(0, (half box)^2), clipped by the env), the same resets, alternating chunks of 100 env steps so
// that load changes hit both alike. Every chunk also compares the observations and rewards of the
// two bit for bit (they must be identical).
// Usage: bench_contact_pairs [scale=1.0] [rounds=3]   (scale multiplies the env steps per round)
#include "../tools/predefined_contacts.h"
#include "pgmorl_sim/env.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using Clock = std::chrono::steady_clock;

namespace {
std::shared_ptr<const mjModel> dynamicModel(const pgmorl_sim::ProblemInfo& p) {
  std::ifstream in(pgmorl_sim::modelPath(p));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string path = "/tmp/bench_contact_pairs_" + std::to_string(getpid()) + ".xml";
  std::ofstream(path) << pgmorl_sim_tools::withDynamicCollision(ss.str());
  char err[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
  std::remove(path.c_str());
  if (!m) {
    std::fprintf(stderr, "bench_contact_pairs: %s: %s\n", p.name.c_str(), err);
    std::exit(1);
  }
  return std::shared_ptr<const mjModel>(m, [](const mjModel* q) { mj_deleteModel(const_cast<mjModel*>(q)); });
}
}  // namespace

int main(int argc, char** argv) {
  const double scale = argc > 1 ? std::atof(argv[1]) : 1.0;
  const int rounds = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  if (!(scale > 0)) {
    std::fprintf(stderr, "usage: %s [scale > 0] [rounds >= 1]\n", argv[0]);
    return 2;
  }
  std::printf("# bench_contact_pairs: best of %d rounds, alternating chunks of 100 env steps, 1 thread\n", rounds);
  std::printf("%-18s %7s %5s %15s %15s %8s %10s\n", "problem", "steps", "pairs", "dynamic [st/s]", "pairs [st/s]",
              "speedup", "identical");
  int failures = 0;
  for (const auto& p : pgmorl_sim::registry()) {
    auto shipped = pgmorl_sim::loadModel(p);
    if (shipped->npair == 0) {
      std::printf("%-18s   (no collisions: collision=\"predefined\" without pairs, as written)\n", p.name.c_str());
      continue;
    }
    auto dyn = dynamicModel(p);
    const int steps = std::max(100, static_cast<int>(scale * (p.name == "MO-Humanoid-v2" ? 600 : 3000)));
    std::mt19937_64 g(23);
    std::normal_distribution<double> nd(0.0, 0.5);
    std::vector<double> actions(static_cast<size_t>(steps) * p.act_dim);
    for (int t = 0; t < steps; ++t)
      for (int i = 0; i < p.act_dim; ++i) actions[static_cast<size_t>(t) * p.act_dim + i] = nd(g) * p.action_high[i];
    auto a = pgmorl_sim::makeEnv(p.name, dyn), b = pgmorl_sim::makeEnv(p.name, shipped);
    std::vector<double> oa(p.obs_dim), ob(p.obs_dim), ra(p.obj_dim), rb(p.obj_dim);
    double best_a = 0, best_b = 0;
    bool identical = true;
    for (int r = 0; r < rounds; ++r) {
      a->reset(0, oa.data());
      b->reset(0, ob.data());
      double ta = 0, tb = 0;
      auto run = [&](pgmorl_sim::Env& env, std::vector<double>& o, std::vector<double>& rw, int t0, int t1, int& resets) {
        const auto c0 = Clock::now();
        for (int t = t0; t < t1; ++t) {
          const auto s = env.step(&actions[static_cast<size_t>(t) * p.act_dim], o.data(), rw.data());
          if (s.terminated || s.truncated) {
            env.reset(static_cast<uint64_t>(t), o.data());
            ++resets;
          }
        }
        return std::chrono::duration<double>(Clock::now() - c0).count();
      };
      for (int t0 = 0, chunk = 0; t0 < steps; t0 += 100, ++chunk) {
        const int t1 = std::min(steps, t0 + 100);
        int na = 0, nb = 0;
        if (chunk % 2 == 0) {
          ta += run(*a, oa, ra, t0, t1, na);
          tb += run(*b, ob, rb, t0, t1, nb);
        } else {
          tb += run(*b, ob, rb, t0, t1, nb);
          ta += run(*a, oa, ra, t0, t1, na);
        }
        if (na != nb || std::memcmp(oa.data(), ob.data(), sizeof(double) * oa.size()) ||
            std::memcmp(ra.data(), rb.data(), sizeof(double) * ra.size()))
          identical = false;
      }
      best_a = std::max(best_a, steps / ta);
      best_b = std::max(best_b, steps / tb);
    }
    if (!identical) ++failures;
    std::printf("%-18s %7d %5d %15.0f %15.0f %8.3f %10s\n", p.name.c_str(), steps, shipped->npair, best_a, best_b,
                best_b / best_a, identical ? "yes" : "NO");
  }
  return failures ? 1 : 0;
}
