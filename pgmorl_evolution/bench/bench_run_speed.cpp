// bench_run_speed: a finished run's throughput against the physics limit of this machine, measured in
// the same invocation, with the breakdown of where the learners' time went (timing.csv).
//
// The limit is cores x the single-thread env-stepping rate (frame_skip mj_step calls and the env's
// own bookkeeping, which bench_envs puts within 1 % of bare mj_step) on trajectories like the run's own:
// rollouts of policies from the run's archive (stochastic actions, as in training, the training
// rollout shape). The same rollouts on `cores` threads at once show what the cores really give together.
//
// Usage: bench_run_speed RUN_DIR [--config FILE] [--profile P] [--policies K] [--cores N] [--rollouts R]
//   RUN_DIR   an output folder of evolution_node with run_summary.txt, timing.csv, policies/
//   --config  the run's config (default: <config dir>/<problem file name>.yaml)
//   --profile the run's profile (default: the summary's)
//   --policies archive policies to roll out, spread over the manifest (default 8)
//   --cores   cores of the limit (default: this machine's)
//   --rollouts rollouts of steps_per_env per policy (default 2; the first starts from resets)
// Exit status 2 on bad input, with a message naming it.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pgmorl/policy_pick.h"
#include "pgmorl/policy_state.h"
#include "pgmorl_evolution/config.h"
#include "pgmorl_evolution/timing.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

namespace {

struct Args {
  std::string dir, config, profile;
  int policies = 8, cores = 0, rollouts = 2;
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "bench_run_speed: %s\nusage: bench_run_speed RUN_DIR [--config FILE] [--profile P] [--policies K] "
               "[--cores N] [--rollouts R]\n",
               why.c_str());
  std::exit(2);
}

int positive(const std::string& flag, const std::string& v) {
  try {
    std::size_t used = 0;
    const int n = std::stoi(v, &used);
    if (used == v.size() && n >= 1 && n <= 4096) return n;
  } catch (const std::exception&) {
  }
  usage(flag + " is '" + v + "', expected an integer in 1..4096");
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(s + " needs a value");
      return argv[++i];
    };
    if (s == "--config") a.config = value();
    else if (s == "--profile") a.profile = value();
    else if (s == "--policies") a.policies = positive(s, value());
    else if (s == "--cores") a.cores = positive(s, value());
    else if (s == "--rollouts") a.rollouts = positive(s, value());
    else if (s == "-h" || s == "--help") usage("help");
    else if (!s.empty() && s[0] == '-') usage("unknown option " + s);
    else if (a.dir.empty()) a.dir = s;
    else usage("more than one RUN_DIR (" + a.dir + ", " + s + ")");
  }
  if (a.dir.empty()) usage("no RUN_DIR");
  if (a.cores == 0) a.cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return a;
}

std::map<std::string, std::string> readSummary(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + " is missing: is the run finished?");
  std::map<std::string, std::string> kv;
  std::string k, v;
  while (in >> k >> v) kv[k] = v;
  for (const char* key : {"problem", "profile", "env_steps", "wall_seconds"})
    if (!kv.count(key)) throw std::invalid_argument(path + " has no '" + key + "' line");
  return kv;
}

// Rolls out each policy `rollouts` x steps on one session per policy; returns physics seconds and steps.
struct Physics {
  double seconds = 0.0;
  int64_t steps = 0;
};
Physics rollOut(const std::string& problem, const std::vector<pgmorl::PolicyState>& policies, int envs, int steps,
                int rollouts, std::shared_ptr<const mjModel> model, uint64_t seed) {
  Physics p;
  pgmorl_sim::Trajectory traj;
  for (std::size_t k = 0; k < policies.size(); ++k) {
    pgmorl_sim::RolloutSession session(problem, envs, seed + 1000 * k, 1, model);
    pgmorl::PolicyState st = policies[k];
    for (int r = 0; r < rollouts; ++r) session.collect(st, steps, seed + 17 * k + r, traj);
    p.seconds += session.timing().physics;
    p.steps += session.timing().env_steps;
  }
  return p;
}

double pct(double part, double whole) { return whole > 0 ? 100.0 * part / whole : 0.0; }

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  try {
    const auto kv = readSummary(a.dir + "/run_summary.txt");
    const std::string problem = kv.at("problem");
    const std::string profile = a.profile.empty() ? kv.at("profile") : a.profile;
    const double wall = std::stod(kv.at("wall_seconds"));
    const double env_steps = std::stod(kv.at("env_steps"));
    const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(problem);
    const std::string config =
        a.config.empty() ? std::string(PGMORL_CONFIG_DIR) + "/" + pgmorl_sim::fileName(problem) + ".yaml" : a.config;
    const pgmorl_evolution::RunConfig rc = pgmorl_evolution::loadProblemConfig(config).run(profile);
    const int envs = rc.learner.num_envs, steps = rc.learner.steps_per_env;

    const std::vector<pgmorl_evolution::StageTiming> stages = pgmorl_evolution::readStageTimings(a.dir + "/timing.csv");
    const pgmorl_evolution::TimingSummary m = pgmorl_evolution::summarizeTiming(stages);

    // the archive's policies; a run whose archive stayed empty (every objective vector outside the
    // origin's orthant, as early in a short Humanoid run) falls back to fresh policies, and says so
    std::vector<pgmorl::PolicyState> pols;
    std::string source = "archive policies";
    try {
      const pgmorl::Manifest man = pgmorl::readManifest(a.dir);
      const int k = std::min<int>(a.policies, static_cast<int>(man.entries.size()));
      for (int i = 0; i < k; ++i) {
        const std::size_t idx = k == 1 ? 0 : static_cast<std::size_t>(i) * (man.entries.size() - 1) / (k - 1);
        pols.push_back(pgmorl::PolicyState::load(man.entries[idx].file));
      }
    } catch (const std::invalid_argument& e) {
      if (std::string(e.what()).find("lists no policies") == std::string::npos) throw;
      source = "FRESH policies (the archive is empty; not the run's own trajectories)";
      for (int i = 0; i < a.policies; ++i)
        pols.push_back(pgmorl::PolicyState::fresh(
            pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64}, 1000 + i));
    }
    const int k = static_cast<int>(pols.size());
    const std::shared_ptr<const mjModel> model = pgmorl_sim::loadModel(info);

    std::printf("bench_run_speed: %s (%s, profile %s), %d cores\n", a.dir.c_str(), problem.c_str(), profile.c_str(),
                a.cores);
    // the limit: one thread alone, then `cores` threads at once on the same rollouts
    const Physics one = rollOut(problem, pols, envs, steps, a.rollouts, model, 1);
    const double rate1 = one.steps / one.seconds;
    std::vector<Physics> par(a.cores);
    {
      std::vector<std::thread> th;
      for (int c = 0; c < a.cores; ++c)
        th.emplace_back([&, c] { par[c] = rollOut(problem, pols, envs, steps, a.rollouts, model, 1); });
      for (auto& t : th) t.join();
    }
    double rate_par = 0.0;
    for (const Physics& p : par) rate_par += p.steps / p.seconds;
    const double limit = a.cores * rate1;
    const double run_rate = env_steps / wall;

    std::printf("physics: %d %s x %d rollouts of %d x %d env steps\n", k, source.c_str(), a.rollouts, envs, steps);
    std::printf("  1 thread:  %.0f env steps/s (%.2f us per env step)\n", rate1, 1e6 / rate1);
    std::printf("  %d threads at once: %.0f env steps/s together (%.2f of %d x 1 thread)\n", a.cores, rate_par,
                rate_par / limit, a.cores);
    std::printf("  LIMIT (%d x 1 thread): %.0f env steps/s\n", a.cores, limit);
    std::printf("run: %.0f env steps in %.1f s = %.0f env steps/s\n", env_steps, wall, run_rate);
    std::printf("RATIO run / limit: %.3f   (run / %d threads at once: %.3f)\n", run_rate / limit, a.cores,
                run_rate / rate_par);

    const double L = m.learner_seconds;
    std::printf("\nwhere the learners' time went (timing.csv: %d stages, %d tasks, %d learners, %.1f s of stages, "
                "%.1f learner-seconds)\n",
                m.stages, m.tasks, m.learners, m.run_seconds, L);
    const double busy = m.physics + m.policy + m.sim_other + m.rollout_transport + m.update + m.sim_eval +
                        m.eval_transport + m.feedback + m.setup + m.learner_other + m.dispatch;
    struct Row {
      const char* name;
      double v;
    };
    const Row rows[] = {
        {"rollout physics (env stepping)", m.physics},
        {"rollout policy and sampling", m.policy},
        {"rollout, rest of the simulator", m.sim_other},
        {"rollout transport and (de)serialisation", m.rollout_transport},
        {"PPO update", m.update},
        {"evaluation physics (simulator)", m.sim_eval},
        {"evaluation transport", m.eval_transport},
        {"feedback and snapshots to messages", m.feedback},
        {"task setup", m.setup},
        {"learner, rest", m.learner_other},
        {"goal and result transport", m.dispatch},
        {"idle in a stage (its tail)", m.idle_in_stage},
        {"idle at stage ends", m.stage_end},
    };
    for (const Row& r : rows) std::printf("  %-42s %10.1f s  %5.1f %%\n", r.name, r.v, pct(r.v, L));
    std::printf("  %-42s %10.1f s  %5.1f %%\n", "sum", busy + m.idle_in_stage + m.stage_end,
                pct(busy + m.idle_in_stage + m.stage_end, L));
    std::printf("  stage ends: selection %.1f s, stage files and checkpoint %.1f s, in all %.1f s of %d stages\n",
                m.selection, m.checkpoint, m.learners > 0 ? m.stage_end / m.learners : 0.0, m.stages);
    std::printf("  evaluation episodes: %llu env steps (%.1f %% of the training steps) at %.0f env steps/s\n",
                static_cast<unsigned long long>(m.eval_steps), pct(static_cast<double>(m.eval_steps), env_steps),
                m.sim_eval > 0 ? m.eval_steps / m.sim_eval : 0.0);
    std::printf("  rollouts stepped on more than one thread (a core free at their start): %llu\n",
                static_cast<unsigned long long>(m.wide_rollouts));
    std::printf("  in-run rollout physics: %.0f env steps/s per learner (%.2f of the 1-thread rate)\n",
                m.physics > 0 ? m.env_steps / m.physics : 0.0, m.physics > 0 ? m.env_steps / m.physics / rate1 : 0.0);
    std::printf("CEILING with this learner (physics share of a busy learner): %.3f\n", busy > 0 ? m.physics / busy : 0.0);
    return 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "bench_run_speed: %s\n", e.what());
    return 2;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "bench_run_speed: %s\n", e.what());
    return 2;
  }
}
