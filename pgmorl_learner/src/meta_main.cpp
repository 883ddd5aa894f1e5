// pgmorl_meta: the META baseline (MAML-TRPO meta-policy over preferences, then adaptation to N
// preferences) on one problem, in process, without ROS.
//   pgmorl_meta --problem MO-Swimmer-v2 --env-steps 12000000 --seed 0 --out DIR [options]
// Exit status: 0 done, 1 run-time failure, 2 bad arguments (the message names the argument).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

#include "pgmorl/hypervolume.h"
#include "pgmorl/pareto.h"
#include "pgmorl/provenance.h"
#include "pgmorl_learner/meta.h"
#include "cli_args.h"

namespace {

void usage(FILE* to) {
  std::fprintf(to,
               "usage: pgmorl_meta --problem NAME --env-steps N --out DIR [--seed S] [--resume] [--plan]\n"
               "  [--threads T] [--meta-batch 40] [--fast-batch 20] [--inner-steps 1] [--fast-lr 0.1]\n"
               "  [--first-order] [--adapt-weights N | --adapt-fraction 0.25] [--adapt-steps 2]\n"
               "  [--rollout-steps horizon] [--max-kl 0.01] [--cg-iters 10] [--cg-damping 1e-5]\n"
               "  [--ls-steps 15] [--ls-ratio 0.8] [--gamma 0.99] [--gae-lambda 1.0] [--hidden 64]\n"
               "  [--eval-episodes 1 (config/humanoid_v2.yaml uses 6)]\n"
               "--meta-batch and --fast-batch not given are halved in turn (not below 5) while the budget holds\n"
               "fewer than 10 meta-iterations of them (docs/META.md, \"Small budgets\").\n"
               "--plan prints how the budget is split and exits. Outputs in DIR: policies/manifest.csv and\n"
               "policies/<id>.policy (the front), adapted.csv (every adapted policy), front.txt, meta_log.csv,\n"
               "meta.policy, meta_checkpoint/ (continued with --resume), provenance.txt and config.yaml (the code,\n"
               "build, machine and settings of the run).\n");
}

using pgmorl_learner::cli::BadArg;
using pgmorl_learner::cli::parseDouble;
using pgmorl_learner::cli::parseInt;
using pgmorl_learner::cli::parseU64;

}  // namespace

int main(int argc, char** argv) {
  pgmorl_learner::MetaConfig cfg;
  std::string out;
  bool resume = false, plan_only = false, have_steps = false;
  pgmorl_learner::MetaFixed fixed;  // batch sizes given on the command line are not fitted to the budget
  try {
    pgmorl_learner::cli::ValuedOptions valued = pgmorl_learner::cli::commonOptions(cfg, out, have_steps);
    valued.insert({
        {"--meta-batch",
         [&](const std::string& v) {
           cfg.meta_batch = parseInt("--meta-batch", v);
           fixed.meta_batch = true;
         }},
        {"--fast-batch",
         [&](const std::string& v) {
           cfg.fast_batch = parseInt("--fast-batch", v);
           fixed.fast_batch = true;
         }},
        {"--inner-steps", [&](const std::string& v) { cfg.inner_steps = parseInt("--inner-steps", v); }},
        {"--fast-lr", [&](const std::string& v) { cfg.fast_lr = parseDouble("--fast-lr", v); }},
        {"--adapt-weights", [&](const std::string& v) { cfg.adapt_weights = parseInt("--adapt-weights", v); }},
        {"--adapt-fraction", [&](const std::string& v) { cfg.adapt_fraction = parseDouble("--adapt-fraction", v); }},
        {"--adapt-steps", [&](const std::string& v) { cfg.adapt_steps = parseInt("--adapt-steps", v); }},
        {"--rollout-steps", [&](const std::string& v) { cfg.rollout_steps = parseInt("--rollout-steps", v); }},
        {"--max-kl", [&](const std::string& v) { cfg.max_kl = parseDouble("--max-kl", v); }},
        {"--cg-iters", [&](const std::string& v) { cfg.cg_iters = parseInt("--cg-iters", v); }},
        {"--cg-damping", [&](const std::string& v) { cfg.cg_damping = parseDouble("--cg-damping", v); }},
        {"--ls-steps", [&](const std::string& v) { cfg.ls_max_steps = parseInt("--ls-steps", v); }},
        {"--ls-ratio", [&](const std::string& v) { cfg.ls_backtrack = parseDouble("--ls-ratio", v); }},
        {"--gamma", [&](const std::string& v) { cfg.gamma = parseDouble("--gamma", v); }},
        {"--gae-lambda", [&](const std::string& v) { cfg.gae_lambda = parseDouble("--gae-lambda", v); }},
        {"--hidden", [&](const std::string& v) { cfg.hidden = parseInt("--hidden", v); }},
        {"--eval-episodes", [&](const std::string& v) { cfg.eval_episodes = parseInt("--eval-episodes", v); }},
    });
    const std::map<std::string, std::function<void()>> flags = {
        {"--resume", [&] { resume = true; }},
        {"--plan", [&] { plan_only = true; }},
        {"--first-order", [&] { cfg.first_order = true; }},
    };
    if (!pgmorl_learner::cli::parseArgs(argc, argv, valued, flags)) {
      usage(stdout);
      return 0;
    }
    pgmorl_learner::cli::requireProblemAndSteps(cfg, have_steps);
    if (out.empty() && !plan_only) throw BadArg("--out is required");
    pgmorl_learner::MetaPlan p;
    try {
      std::string note;
      cfg = pgmorl_learner::fitMetaToBudget(cfg, fixed, &note);
      if (!note.empty()) std::printf("fit: %s\n", note.c_str());
      p = pgmorl_learner::planMeta(cfg);  // unknown problem, bad values, a budget that does not fit
    } catch (const std::invalid_argument& e) {
      throw BadArg(e.what());
    }
    std::printf("plan: %d meta-iterations of %llu env steps (%llu), %d preferences x %d adaptation steps of %llu "
                "(%llu), %llu of %llu budget steps used (adaptation %.1f %%), %d evaluation episode(s) each\n",
                p.meta_iterations, static_cast<unsigned long long>(p.iteration_steps),
                static_cast<unsigned long long>(p.meta_steps), p.adapt_weights, cfg.adapt_steps,
                static_cast<unsigned long long>(p.batch_steps), static_cast<unsigned long long>(p.adapt_steps),
                static_cast<unsigned long long>(p.meta_steps + p.adapt_steps),
                static_cast<unsigned long long>(cfg.env_steps),
                100.0 * static_cast<double>(p.adapt_steps) / static_cast<double>(p.meta_steps + p.adapt_steps),
                p.eval_episodes);
    if (plan_only) return 0;
  } catch (const BadArg& e) {
    std::fprintf(stderr, "pgmorl_meta: %s\n", e.what());
    usage(stderr);
    return 2;
  }
  try {
    // the code, build, machine and settings that make this run, before it computes anything (and
    // only once the folder is known to be free, or the run in it is resumed)
    pgmorl_learner::checkMetaFolder(out, resume);
    std::filesystem::create_directories(out);
    pgmorl::recordProvenance(out, cfg.settingsYaml(), resume);
    const pgmorl_learner::MetaResult r = pgmorl_learner::runMeta(cfg, out, resume, [](const std::string& s) {
      std::printf("%s\n", s.c_str());
      std::fflush(stdout);
    });
    pgmorl::Front front;
    for (const auto& a : r.adapted)
      if (a.on_front) front.push_back(a.objectives);
    const double hv = front.empty() ? 0.0 : pgmorl::hypervolume(front, pgmorl::Objectives(front[0].size(), 0.0));
    std::printf("finished: %zu adapted policies, %zu on the front, HV %.6g, %llu env steps; front in %s/policies\n",
                r.adapted.size(), front.size(), hv, static_cast<unsigned long long>(r.env_steps), out.c_str());
    return 0;
  } catch (const std::invalid_argument& e) {  // e.g. a checkpoint of another run
    std::fprintf(stderr, "pgmorl_meta: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pgmorl_meta: failed: %s\n", e.what());
    return 1;
  }
}
