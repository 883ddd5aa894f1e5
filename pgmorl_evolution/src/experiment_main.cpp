// pgmorl_experiment: runs an experiment plan (problems x algorithms x seeds x profile) one run at
// a time, each through run.launch problem:=<problem> (launch_checked.sh, so a failed run is seen).
// Finished runs are skipped, interrupted ones resume from their checkpoint, and every finished
// run adds one row to the results table and writes its learning curve (curve.csv).
//
//   pgmorl_experiment PLAN.yaml [--dry-run] [--launcher PATH]
//
// The plan format is in pgmorl_evolution/experiment.h. Exit status: 0 all runs finished, 1 a run
// failed (the others still ran; it stays resumable), 2 bad command line or plan (nothing ran),
// 130 interrupted (the running run stays resumable).
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "pgmorl_evolution/experiment.h"

namespace fs = std::filesystem;
using namespace pgmorl_evolution;

namespace {

volatile sig_atomic_t g_stop = 0;
volatile pid_t g_child = 0;

void onSignal(int sig) {
  g_stop = 1;
  if (g_child > 0) kill(-g_child, sig == SIGTERM ? SIGINT : sig);  // roslaunch shuts down on SIGINT
}

int usage(const char* msg) {
  if (msg) std::fprintf(stderr, "pgmorl_experiment: %s\n", msg);
  std::fprintf(stderr, "usage: pgmorl_experiment PLAN.yaml [--dry-run] [--launcher PATH]\n");
  return 2;
}

uint64_t stepsPerIteration(const std::map<std::string, std::string>& kv, const std::vector<CurvePoint>& curve) {
  if (kv.count("env_steps_per_iteration")) return std::stoull(kv.at("env_steps_per_iteration"));
  // older summaries: the last stage ends at T_total iterations, which spend the budget
  if (!curve.empty() && curve.back().iterations > 0 && kv.count("budget_env_steps")) {
    return std::stoull(kv.at("budget_env_steps")) / static_cast<uint64_t>(curve.back().iterations);
  }
  return 0;
}

// Results row and curve of a finished run; prints one line.
void record(const Plan& plan, const PlannedRun& run, const std::string& prefix) {
  const ResultRow r = summarizeRun(run);
  auto curve = learningCurve(run.dir, 0);
  const uint64_t per_it = stepsPerIteration(readRunSummary(run.dir), curve);
  for (auto& c : curve) c.env_steps = static_cast<uint64_t>(c.iterations) * per_it;
  writeLearningCurve(run.dir, curve);
  const bool added = appendResult(plan.results_csv, r);
  std::printf("%s env steps %llu, wall %.0f s, archive %zu, HV %.6g, sparsity %.6g, EU %.6g, cardinality %zu%s\n",
              prefix.c_str(), static_cast<unsigned long long>(r.env_steps), r.wall_seconds, r.archive_size,
              r.hypervolume, r.sparsity, r.expected_utility, r.cardinality, added ? " (row added)" : "");
}

// Runs one launch; returns its exit status (-1 when it died by a signal or could not start). With a
// time limit, a launch that runs past it is stopped as Ctrl-C stops it (SIGINT to its process group:
// the last checkpoint stays, so the run resumes next time), then killed if it has not ended a minute
// later; *timed_out says so.
int launch(const Plan& plan, const PlannedRun& run, bool resume, const std::string& launcher, const std::string& prefix,
           bool* timed_out) {
  *timed_out = false;
  fs::create_directories(run.dir);
  std::vector<std::string> args = {launcher, "pgmorl_evolution", "run.launch", "problem:=" + run.problem, "profile:=" + run.profile,
                                   "algorithm:=" + run.algorithm, "seed:=" + std::to_string(run.seed),
                                   "output_dir:=" + run.dir, std::string("resume:=") + (resume ? "true" : "false"),
                                   "markers:=false"};
  for (const auto& kv : run.launch_args) args.push_back(kv.first + ":=" + kv.second);
  int fds[2];
  if (pipe(fds) != 0) return -1;
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    setpgid(0, 0);
    setpriority(PRIO_PROCESS, 0, plan.nice);
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    close(fds[0]);
    close(fds[1]);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(launcher.c_str(), argv.data());
    std::fprintf(stderr, "pgmorl_experiment: cannot start %s: %s\n", launcher.c_str(), std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pid);
  g_child = pid;
  close(fds[1]);
  std::atomic<bool> ended{false}, expired{false};
  std::thread watchdog;
  if (run.time_limit_s > 0) {
    watchdog = std::thread([&] {
      const auto t0 = std::chrono::steady_clock::now();
      auto waited = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
      while (!ended && waited() < run.time_limit_s) std::this_thread::sleep_for(std::chrono::milliseconds(200));
      if (ended) return;
      expired = true;
      kill(-pid, SIGINT);
      const double stop_at = waited() + 60.0;
      while (!ended && waited() < stop_at) std::this_thread::sleep_for(std::chrono::milliseconds(200));
      if (!ended) kill(-pid, SIGKILL);
    });
  }
  // the plan's niceness for every process of the launch, nodes started later included (applyNice:
  // each node is in a session, and so a scheduling group, of its own)
  std::thread keeper([&] {
    while (!ended) {
      applyNice(pid, plan.nice);
      for (int p : descendantProcesses(pid)) applyNice(p, plan.nice);
      for (int i = 0; i < 25 && !ended; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  });
  std::ofstream log(run.dir + "/launch.log", std::ios::app);
  FILE* in = fdopen(fds[0], "r");
  char buf[8192];
  while (in && std::fgets(buf, sizeof buf, in)) {
    log << buf;
    log.flush();
    const std::string line(buf);
    // the per-generation progress, the end, and whatever went wrong
    if (line.find("evolution_node: generation") != std::string::npos ||
        line.find("evolution_node: finished") != std::string::npos ||
        line.find("evolution_node: resumed") != std::string::npos || line.find("ERROR") != std::string::npos ||
        line.find("FATAL") != std::string::npos || line.find("pgmorl_experiment:") != std::string::npos) {
      std::string clean;  // without the colour escapes of roslaunch
      for (std::size_t i = 0; i < line.size(); ++i) {
        if (line[i] == '\x1b') {
          while (i < line.size() && line[i] != 'm') ++i;
          continue;
        }
        clean += line[i];
      }
      const auto at = clean.find("evolution_node: ");
      std::printf("%s %s", prefix.c_str(), at == std::string::npos ? clean.c_str() : clean.c_str() + at + 16);
      if (clean.empty() || clean.back() != '\n') std::printf("\n");
      std::fflush(stdout);
    }
  }
  if (in) std::fclose(in);
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  ended = true;
  if (watchdog.joinable()) watchdog.join();
  keeper.join();
  *timed_out = expired;
  g_child = 0;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::string plan_path, launcher;
  bool dry = false;
  if (const char* env = std::getenv("PGMORL_LAUNCHER")) launcher = env;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dry-run") {
      dry = true;
    } else if (a == "--launcher") {
      if (++i >= argc) return usage("--launcher needs a path");
      launcher = argv[i];
    } else if (a == "-h" || a == "--help") {
      usage(nullptr);
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else if (plan_path.empty()) {
      plan_path = a;
    } else {
      return usage("one plan at a time");
    }
  }
  if (plan_path.empty()) return usage("no plan given");
  Plan plan;
  std::optional<ExperimentLock> lock;  // held until the runner ends
  try {
    plan = loadPlan(plan_path);
    checkWritable(plan);
    if (!dry) lock.emplace(plan.output_root);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pgmorl_experiment: %s\n", e.what());
    return 2;
  }
  if (!dry && (launcher.empty() || access(launcher.c_str(), X_OK) != 0)) {
    return usage(("no executable launcher '" + launcher + "' (--launcher or PGMORL_LAUNCHER: launch_checked.sh)").c_str());
  }
  const std::size_t n = plan.runs.size();
  std::printf("pgmorl_experiment: %s: %zu runs, results %s\n", plan.file.c_str(), n, plan.results_csv.c_str());
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  int failed = 0;
  for (std::size_t k = 0; k < n && !g_stop; ++k) {
    const PlannedRun& run = plan.runs[k];
    const std::string prefix = "[" + std::to_string(k + 1) + "/" + std::to_string(n) + "] " + run.tag();
    const RunState state = runState(run.dir);
    if (dry) {
      std::printf("%s: %s, %s\n", prefix.c_str(), runStateName(state), run.dir.c_str());
      continue;
    }
    try {
      if (state == RunState::kFinished) {
        std::printf("%s: finished earlier, skipped\n", prefix.c_str());
        record(plan, run, prefix + ":");
        continue;
      }
      std::printf("%s: %s in %s\n", prefix.c_str(), state == RunState::kResumable ? "resuming" : "starting",
                  run.dir.c_str());
      const auto t0 = std::chrono::steady_clock::now();
      bool timed_out = false;
      const int rc = launch(plan, run, state == RunState::kResumable, launcher, prefix + " |", &timed_out);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (timed_out && !g_stop) {
        ++failed;
        std::printf("%s: STOPPED at its time limit of %.0f s; it resumes from its last checkpoint next time; the plan "
                    "goes on\n",
                    prefix.c_str(), run.time_limit_s);
        continue;
      }
      if (g_stop) {
        std::printf("%s: interrupted after %.0f s; the plan continues from its checkpoint next time\n", prefix.c_str(), s);
        break;
      }
      if (rc != 0 || runState(run.dir) != RunState::kFinished) {
        ++failed;
        std::printf("%s: FAILED (exit status %d after %.0f s), see %s/launch.log; the plan goes on\n", prefix.c_str(),
                    rc, s, run.dir.c_str());
        continue;
      }
      record(plan, run, prefix + ": finished in " + std::to_string(static_cast<long>(s)) + " s:");
    } catch (const std::exception& e) {
      ++failed;
      std::printf("%s: FAILED: %s\n", prefix.c_str(), e.what());
    }
  }
  if (g_stop) return 130;
  if (!dry) std::printf("pgmorl_experiment: %zu runs, %d failed; results in %s\n", n, failed, plan.results_csv.c_str());
  return failed ? 1 : 0;
}
