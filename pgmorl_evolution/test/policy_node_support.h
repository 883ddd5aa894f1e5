#pragma once
// Helpers of the policy_node rostests: child processes (the nodes as a user starts them) and run
// folders of one policy for problems without a trained fixture.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pgmorl/policy_state.h"
#include "pgmorl_sim/env.h"

#ifndef POLICY_NODE_BIN
#error "POLICY_NODE_BIN must be defined"
#endif
#ifndef FIXTURE_DIR
#error "FIXTURE_DIR must be defined"
#endif

namespace policy_node_test {

// A child process, stopped (SIGINT, then SIGKILL) when it goes out of scope.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::string& log) {
    std::fflush(stdout);  // else the child's freopen writes the parent's pending output a second time
    pid_ = fork();
    if (pid_ == 0) {
      std::FILE* f = std::freopen(log.c_str(), "w", stdout);
      (void)f;
      dup2(fileno(stdout), fileno(stderr));
      std::vector<char*> a;
      for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
      a.push_back(nullptr);
      execvp(a[0], a.data());
      std::_Exit(127);
    }
  }
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  // Exit status once it ended by itself within `seconds` (-1 when it still runs; then it is stopped).
  int wait(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (pid_ > 0 && std::chrono::steady_clock::now() < end) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    stop();
    return -1;
  }
  void stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGINT);
    for (int i = 0; i < 150; ++i) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) {
        pid_ = -1;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

inline std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A run folder of one policy (manifest row, policy file, run_summary.txt naming the problem).
inline void writeRun(const std::filesystem::path& dir, const std::string& problem, const pgmorl::PolicyState& p,
                     int64_t id, const std::vector<double>& objectives) {
  namespace fs = std::filesystem;
  const auto& info = pgmorl_sim::problemInfo(problem);
  fs::create_directories(dir / "policies");
  p.save((dir / "policies" / (std::to_string(id) + ".policy")).string());
  std::ofstream m(dir / "policies" / "manifest.csv");
  m << "policy_id";
  for (const auto& n : info.objective_names) {
    std::string c = n;
    for (char& ch : c) if (ch == ' ') ch = '_';
    m << ",obj_" << c;
  }
  for (int i = 0; i < info.obj_dim; ++i) m << ",w" << i + 1;
  m << ",generation,file\n" << id;
  m.precision(17);
  for (double f : objectives) m << ',' << f;
  for (int i = 0; i < info.obj_dim; ++i) m << ',' << (i == 0 ? 1 : 0);
  m << ",0," << id << ".policy\n";
  std::ofstream(dir / "run_summary.txt") << "problem " << problem << "\n";
}

inline std::string hex(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", x);
  return b;
}

}  // namespace policy_node_test
