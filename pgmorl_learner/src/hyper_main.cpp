// pgmorl_hyper: a hypernetwork over preferences (pgmorl_learner/hyper.h) on one problem, in process,
// without ROS.
//   pgmorl_hyper --problem MO-Swimmer-v2 --env-steps 12000000 --seed 0 --out DIR [options]
// Exit status: 0 done, 1 run-time failure, 2 bad arguments (the message names the argument).
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "cli_args.h"
#include "pgmorl_learner/hyper.h"

namespace {

using pgmorl_learner::cli::BadArg;
using pgmorl_learner::cli::parseDouble;
using pgmorl_learner::cli::parseInt;
using pgmorl_learner::cli::parseU64;

void usage(FILE* to) {
  std::fprintf(to,
               "usage: pgmorl_hyper --problem NAME --env-steps N --out DIR [--seed S] [--threads 2]\n"
               "  [--tasks 6] [--warmup single|grid] [--warmup-fraction 0.15] [--init-fit-steps 2000]\n"
               "  [--hidden 128] [--embed 10] [--out-init 1e-3]\n"
               "  [--fit gradient|distill] [--hyper-lr 3e-4] [--fit-lr 1e-3] [--fit-steps 50] [--final-prefs 51]\n"
               "  [--gamma 0.995] [--gae-lambda 0.95] [--lr 3e-4] [--eval-episodes 1]\n"
               "The PPO settings not named are the learner defaults (include/pgmorl/settings.h), which are those\n"
               "of config/swimmer_v2.yaml. Every env step, evaluations included, counts against --env-steps.\n"
               "Outputs in DIR: policies/manifest.csv and policies/<id>.policy (the front), front.txt, log.csv,\n"
               "hyper.net, run_summary.txt, provenance.txt and config.yaml.\n");
}

}  // namespace

int main(int argc, char** argv) {
  pgmorl_learner::HyperConfig cfg;
  std::string out;
  bool have_steps = false;
  try {
    pgmorl_learner::cli::ValuedOptions valued = pgmorl_learner::cli::commonOptions(cfg, out, have_steps);
    valued.insert({
        {"--tasks", [&](const std::string& v) { cfg.tasks = parseInt("--tasks", v); }},
        {"--warmup", [&](const std::string& v) { cfg.warmup = v; }},
        {"--init-fit-steps", [&](const std::string& v) { cfg.init_fit_steps = parseInt("--init-fit-steps", v); }},
        {"--warmup-fraction", [&](const std::string& v) { cfg.warmup_fraction = parseDouble("--warmup-fraction", v); }},
        {"--hidden", [&](const std::string& v) { cfg.hidden = parseInt("--hidden", v); }},
        {"--embed", [&](const std::string& v) { cfg.embed = parseInt("--embed", v); }},
        {"--out-init", [&](const std::string& v) { cfg.out_init = parseDouble("--out-init", v); }},
        {"--fit", [&](const std::string& v) { cfg.fit = v; }},
        {"--hyper-lr", [&](const std::string& v) { cfg.hyper_lr = parseDouble("--hyper-lr", v); }},
        {"--fit-lr", [&](const std::string& v) { cfg.fit_lr = parseDouble("--fit-lr", v); }},
        {"--fit-steps", [&](const std::string& v) { cfg.fit_steps = parseInt("--fit-steps", v); }},
        {"--final-prefs", [&](const std::string& v) { cfg.final_prefs = parseInt("--final-prefs", v); }},
        {"--gamma", [&](const std::string& v) { cfg.learner.gamma = parseDouble("--gamma", v); }},
        {"--gae-lambda", [&](const std::string& v) { cfg.learner.gae_lambda = parseDouble("--gae-lambda", v); }},
        {"--lr", [&](const std::string& v) { cfg.learner.lr = parseDouble("--lr", v); }},
        {"--eval-episodes", [&](const std::string& v) { cfg.learner.eval_episodes = parseInt("--eval-episodes", v); }},
    });
    if (!pgmorl_learner::cli::parseArgs(argc, argv, valued)) {
      usage(stdout);
      return 0;
    }
    pgmorl_learner::cli::requireProblemAndSteps(cfg, have_steps);
    if (out.empty()) throw BadArg("--out is required");
    try {
      cfg.validate();
    } catch (const std::invalid_argument& e) {
      throw BadArg(e.what());
    }
  } catch (const BadArg& e) {
    std::fprintf(stderr, "pgmorl_hyper: %s\n", e.what());
    usage(stderr);
    return 2;
  }
  try {
    const pgmorl_learner::HyperResult r = pgmorl_learner::runHyper(cfg, out, [](const std::string& s) {
      std::printf("%s\n", s.c_str());
      std::fflush(stdout);
    });
    std::printf("finished: %zu front points, HV %.6g, sparsity %.6g, %llu env steps; front in %s/policies\n",
                r.front.size(), r.hypervolume, r.sparsity, static_cast<unsigned long long>(r.env_steps), out.c_str());
    return 0;
  } catch (const std::invalid_argument& e) {  // e.g. an unknown problem, a budget that holds no iteration
    std::fprintf(stderr, "pgmorl_hyper: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pgmorl_hyper: failed: %s\n", e.what());
    return 1;
  }
}
