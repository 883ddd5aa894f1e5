// Parallel scaling of in-process rollouts: RolloutSession with 1 and with 2 stepping threads on
// every problem (E envs x T steps, fresh 64-64 policy; E = the learner's num_envs of the
// problem's config/*.yaml, read from PGMORL_CONFIG_DIR when set, else 4), measured side by side
// in alternating repetitions; prints env-steps/s, the speed-up and the parallel efficiency, and
// checks that both thread counts give bit-identical trajectories (threads must not change results).
// Usage: bench_rollout_scaling [steps_per_env=512] [reps=3] [problem ...]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "pgmorl/policy_state.h"
#include "pgmorl_sim/rollout.h"

namespace {

// learner/num_envs of config/<problem>.yaml (a plain line scan: the simulator has no config
// loader); 4 when the file or the key is absent.
int envsOf(const std::string& problem) {
  const char* dir = std::getenv("PGMORL_CONFIG_DIR");
  if (!dir) return 4;
  std::ifstream in(std::string(dir) + "/" + pgmorl_sim::fileName(problem) + ".yaml");
  std::string line;
  bool learner = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ' && line[0] != '#') learner = line.rfind("learner:", 0) == 0;
    const auto k = line.find("num_envs:");
    if (learner && k != std::string::npos) return std::atoi(line.c_str() + k + 9);
  }
  return 4;
}

double collectOnce(const std::string& problem, int threads, int steps, std::shared_ptr<const mjModel> model,
                   pgmorl_sim::Trajectory& traj) {
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(problem);
  pgmorl::NetShape shape{info.obs_dim, info.act_dim, info.obj_dim, 64};
  pgmorl::PolicyState policy = pgmorl::PolicyState::fresh(shape, 7);
  pgmorl_sim::RolloutSession session(problem, envsOf(problem), 100, threads, model);
  session.collect(policy, 8, 1, traj);  // start the session (resets) outside the timing
  const auto t0 = std::chrono::steady_clock::now();
  session.collect(policy, steps, 2, traj);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool sameTrajectory(const pgmorl_sim::Trajectory& a, const pgmorl_sim::Trajectory& b) {
  return a.observations.size() == b.observations.size() &&
         std::memcmp(a.observations.data(), b.observations.data(), a.observations.size() * sizeof(float)) == 0 &&
         std::memcmp(a.rewards.data(), b.rewards.data(), a.rewards.size() * sizeof(double)) == 0 &&
         a.terminated == b.terminated && a.truncated == b.truncated;
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 512;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 3;
  if (steps < 1 || reps < 1) {
    std::fprintf(stderr, "usage: bench_rollout_scaling [steps_per_env>=1] [reps>=1] [problem ...]\n");
    return 2;
  }
  std::vector<std::string> problems;
  for (int i = 3; i < argc; ++i) problems.push_back(argv[i]);
  if (problems.empty())
    for (const auto& p : pgmorl_sim::registry()) problems.push_back(p.name);
  pgmorl_sim::installMujocoHandlers();

  std::printf("bench_rollout_scaling: RolloutSession, default envs x %d steps, fresh 64-64 policy, best of %d "
              "alternating repetitions per thread count\n", steps, reps);
  std::printf("%-18s %4s %8s %14s %14s %8s %10s %9s\n", "problem", "envs", "steps", "1 thread [st/s]",
              "2 threads [st/s]", "speedup", "efficiency", "identical");
  for (const auto& name : problems) {
    const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(name);
    auto model = pgmorl_sim::loadModel(info);
    double best1 = 1e30, best2 = 1e30;
    bool identical = true;
    pgmorl_sim::Trajectory t1, t2;
    for (int r = 0; r < reps; ++r) {
      best1 = std::min(best1, collectOnce(name, 1, steps, model, t1));
      best2 = std::min(best2, collectOnce(name, 2, steps, model, t2));
      identical = identical && sameTrajectory(t1, t2);
    }
    const int envs = envsOf(name);
    const double n = static_cast<double>(envs) * steps;
    const double s1 = n / best1, s2 = n / best2;
    std::printf("%-18s %4d %8.0f %14.0f %14.0f %8.2f %9.0f%% %9s\n", name.c_str(), envs, n, s1, s2,
                s2 / s1, 100.0 * (s2 / s1) / 2.0, identical ? "yes" : "NO");
  }
  return 0;
}
