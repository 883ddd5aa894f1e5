// What a C++ problem library exports, so that pgmorl_sim's registry can load it at run time.
//
// A package that brings problems written in C++ builds a shared library holding Env subclasses
// (env.h: writeObs, readProgress, computeReward, isTerminated, ...) and one function that appends
// their registry entries, exported with PGMORL_SIM_EXPORT_PROBLEMS:
//
//   void myProblems(pgmorl_sim::ProblemList& out) {
//     pgmorl_sim::ProblemInfo p;
//     p.name = "MyRobot-v0"; p.model_file = "my_robot.xml"; ...; p.create = &pgmorl_sim::createEnvOf<MyRobot>;
//     out.push_back(p);
//   }
//   PGMORL_SIM_EXPORT_PROBLEMS(myProblems)
//
// The package's problems manifest (`problems.yaml`, exported in its package.xml) names the library;
// docs/OWN_PROBLEM.md walks through it. The entry's model_file is found in the manifest's model_dir.
// The loader fills package, kind, declared_in and model_path; the library fills the rest.
#pragma once

#include <memory>
#include <vector>

#include "pgmorl_sim/env.h"

namespace pgmorl_sim {

using ProblemList = std::vector<ProblemInfo>;

// Changes whenever ProblemInfo or the Env hooks change shape; a library built against other
// headers is refused with a message instead of crashing. The size of ProblemInfo is checked too.
constexpr int kProblemPluginAbi = 1;

// A factory for an Env subclass whose constructor takes (info, model).
template <class E>
std::unique_ptr<Env> createEnvOf(const ProblemInfo& info, std::shared_ptr<const mjModel> model) {
  return std::unique_ptr<Env>(new E(info, std::move(model)));
}

}  // namespace pgmorl_sim

// The two C symbols the registry looks up with dlsym.
#define PGMORL_SIM_EXPORT_PROBLEMS(FUNCTION)                                                        \
  extern "C" __attribute__((visibility("default"))) void pgmorl_sim_problem_abi(int* abi,          \
                                                                                 unsigned long* s) { \
    *abi = ::pgmorl_sim::kProblemPluginAbi;                                                         \
    *s = sizeof(::pgmorl_sim::ProblemInfo);                                                         \
  }                                                                                                 \
  extern "C" __attribute__((visibility("default"))) void pgmorl_sim_problems(                      \
      ::pgmorl_sim::ProblemList* out) {                                                             \
    FUNCTION(*out);                                                                                 \
  }
