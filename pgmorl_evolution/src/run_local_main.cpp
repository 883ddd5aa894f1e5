// pgmorl_run_local: one whole run in one process, without ROS: the problem's config (read as
// evolution_node reads it, problemConfigPath), the RunLoop of evolution_node and in-process
// learners (LocalLearner: the learner_node's MOPG task on MuJoCo envs in this process), writing the
// same files to the output folder as a run through the node graph.
// Exit status: 0 for a finished run, 1 when the run failed, 2 for bad arguments.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pgmorl_evolution/config.h"
#include "pgmorl_evolution/local_learner.h"
#include "pgmorl_evolution/node_params.h"
#include "pgmorl_evolution/run_loop.h"

namespace {

const char* kUsage =
    "usage: pgmorl_run_local --problem NAME --output DIR [--config FILE] [--profile NAME] [--seed N] [--algorithm NAME]\n"
    "                        [--num-tasks N] [--learners N] [--threads N] [--resume] [--overwrite] [--quiet]\n"
    "  --problem NAME    registry name or config file name (e.g. MO-Swimmer-v2, swimmer_v2)\n"
    "  --output DIR      run folder (the same files as evolution_node's output_dir)\n"
    "  --config FILE     run settings instead of the problem's shipped config (as config:= of the launch files)\n"
    "  --profile NAME    budget profile of the config (profile_<NAME>; default quick)\n"
    "  --seed N          run seed (default 0)\n"
    "  --algorithm NAME  pgmorl or a baseline the config allows (default pgmorl)\n"
    "  --num-tasks N     tasks per generation instead of the config's evolution/num_tasks\n"
    "  --learners N      in-process learners training tasks side by side (default 1)\n"
    "  --threads N       env-stepping threads per learner (default 1)\n"
    "  --resume          continue from DIR/checkpoint.bin\n"
    "  --overwrite       start afresh over an earlier run in DIR\n"
    "  --quiet           only warnings, errors and the last line\n";

struct BadArgument : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

int toInt(const std::string& flag, const std::string& v, int lo, int hi) {
  std::size_t used = 0;
  long n = 0;
  try {
    n = std::stol(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || v.empty() || n < lo || n > hi)
    throw BadArgument(flag + " is '" + v + "', expected an integer in " + std::to_string(lo) + ".." +
                      std::to_string(hi));
  return static_cast<int>(n);
}

struct Args {
  std::string problem, output, config, profile = "quick", algorithm = "pgmorl";
  int seed = 0, learners = 1, threads = 1;
  std::optional<int> num_tasks;
  bool resume = false, overwrite = false, quiet = false;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw BadArgument(f + " needs a value");
      return argv[++i];
    };
    if (f == "--problem")
      a.problem = value();
    else if (f == "--output")
      a.output = value();
    else if (f == "--config")
      a.config = value();
    else if (f == "--profile")
      a.profile = value();
    else if (f == "--algorithm")
      a.algorithm = value();
    else if (f == "--seed")
      a.seed = toInt(f, value(), 0, 2147483647);
    else if (f == "--num-tasks")
      a.num_tasks = toInt(f, value(), 1, 1000000);
    else if (f == "--learners")
      a.learners = toInt(f, value(), 1, 256);
    else if (f == "--threads")
      a.threads = toInt(f, value(), 1, 256);
    else if (f == "--resume")
      a.resume = true;
    else if (f == "--overwrite")
      a.overwrite = true;
    else if (f == "--quiet")
      a.quiet = true;
    else if (f == "--help" || f == "-h")
      throw BadArgument("");
    else
      throw BadArgument("unknown argument '" + f + "'");
  }
  if (a.problem.empty()) throw BadArgument("--problem is required");
  if (a.output.empty()) throw BadArgument("--output is required");
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  Args a;
  try {
    a = parse(argc, argv);
  } catch (const BadArgument& e) {
    if (*e.what()) std::cerr << "pgmorl_run_local: " << e.what() << "\n";
    std::cerr << kUsage;
    return *e.what() ? 2 : 0;
  }
  using L = pgmorl_evolution::RunLoopObserver::Level;
  try {
    // the config of the problem as its package ships it (an unknown problem: the registry's names),
    // or the user's file, which must be of the same problem
    const std::string path = a.config.empty() ? pgmorl_evolution::problemConfigPath(a.problem) : a.config;
    const pgmorl_evolution::ConfigValue root = pgmorl_evolution::readYamlFile(path);
    const pgmorl_evolution::ProblemConfig config = pgmorl_evolution::parseProblemConfig(root, {path, ""});
    pgmorl_evolution::checkConfigProblem(config, path, a.problem);
    pgmorl_evolution::NodeSettings s;
    s.algorithm = a.algorithm;
    s.seed = a.seed;
    s.profile = a.profile;
    s.num_tasks = a.num_tasks;
    s.output_dir = a.output;
    s.resume = a.resume;
    s.overwrite = a.overwrite;
    for (int k = 0; k < a.learners; ++k) s.learners.push_back("local_learner_" + std::to_string(k));
    pgmorl_evolution::NodeParams p;
    try {
      p = pgmorl_evolution::makeNodeParams(config, s);
    } catch (const pgmorl_evolution::BadNodeParam& e) {
      throw std::invalid_argument("setting " + e.key + " " + e.why() + " (config " + path + ")");
    }
    pgmorl_evolution::RunLoopObserver obs;
    obs.log = [quiet = a.quiet](L level, const std::string& line) {
      if (level == L::kDebug) return;
      const bool last = line.find(": finished in ") != std::string::npos;
      if (quiet && level == L::kInfo && !last) return;
      (level == L::kInfo ? std::cout : std::cerr)
          << (level == L::kWarn ? "[WARN] " : level == L::kError ? "[ERROR] " : "") << line << std::endl;
    };
    pgmorl_evolution::RunLoop loop(p, obs, "pgmorl_run_local");
    loop.record(pgmorl_evolution::runRecord(root, p, pgmorl_evolution::nodeParamKeys(), false));
    loop.open();  // a bad checkpoint or an earlier run stops here, nothing written
    std::vector<std::unique_ptr<pgmorl_evolution::LearnerClient>> clients;
    for (const auto& name : p.learners)
      clients.push_back(std::make_unique<pgmorl_evolution::LocalLearner>(
          name, p.problem, [&loop](const pgmorl_evolution::Task& t) { return loop.goal(t); }, a.threads));
    pgmorl_evolution::LearnerPool pool(std::move(clients), pgmorl_evolution::poolSettings(p));
    loop.lockOutput();
    loop.start(pool);
    while (loop.step()) {
    }
    loop.finish();
  } catch (const std::exception& e) {
    const std::string what = e.what();
    std::cerr << (what.rfind("pgmorl_run_local: ", 0) == 0 ? "" : "pgmorl_run_local: ") << what << std::endl;
    return 1;
  }
  return 0;
}
