// Declared problems: a problem written as a YAML file beside an MJCF model instead of a C++ Env
// class. The vocabulary (observation blocks, action bounds, objectives as sums of terms,
// termination rules, horizon, frame skip, reset noise) is documented in docs/PROBLEM_YAML.md;
// pgmorl_sim/problems/declared/ declares the built-in problems with it.
//
// The file is read, checked against the compiled model and compiled once, at load, into index
// arrays and small structs (Declaration); DeclaredEnv steps from those alone, so a declared problem
// runs as fast as a C++ class, and a declaration written like a built-in gives its observations,
// rewards and terminations bit for bit (the test test_declared_problems holds them side by side).
#pragma once

#include "pgmorl_sim/env.h"

#include <memory>
#include <string>
#include <vector>

namespace pgmorl_sim {

// The compiled form of one problem YAML file (defined in declared_problem.cpp).
struct Declaration;

// Reads, validates and compiles the problem declared in `yaml_path`. The model path (key `model`)
// is taken relative to the YAML file's folder unless absolute; the model is compiled once and
// every name, index range, size and the timestep of the declaration are checked against it.
// `package` is recorded in the entry. Returns a filled entry (kind "yaml", declared_in =
// yaml_path, model_path absolute) whose `create` builds a DeclaredEnv; `create` with a null model
// uses the model compiled here, with another model it checks that model's sizes first.
// Any bad input (unreadable or malformed YAML, unknown key or term, wrong type, unknown joint /
// body / sensor name, index out of range, sizes that do not fit the model, missing model file):
// std::invalid_argument whose message starts with "<yaml_path>: <key>: ".
ProblemInfo loadDeclaredProblem(const std::string& yaml_path, const std::string& package = "");

}  // namespace pgmorl_sim
