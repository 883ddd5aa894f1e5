// Internal to pgmorl_envs: the problem classes' factory and the model size check.
#pragma once

#include "pgmorl_sim/env.h"

namespace pgmorl_sim {

// Throws std::invalid_argument when `m` does not have the sizes problem `info` needs.
void checkModel(const ProblemInfo& info, const mjModel* m);
// New env of problem `info` on a checked model.
std::unique_ptr<Env> createEnv(const ProblemInfo& info, std::shared_ptr<const mjModel> model);

}  // namespace pgmorl_sim
