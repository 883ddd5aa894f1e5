#pragma once
// One MOPG task as a learner trains it: the goal of the pgmorl_msgs/Task action without ROS
// (pgmorl_learner/conversions.h converts between the two).
#include <cstdint>
#include <string>
#include <vector>

#include "pgmorl/policy_state.h"
#include "pgmorl_learner/mopg.h"

namespace pgmorl_learner {

struct LearnerTask {
  uint64_t task_id = 0;                       // chosen by the sender, echoed in the result [-]
  std::string problem;                        // registry name the policy is for; "" = not stated
  pgmorl::PolicyState policy;                 // inherited whole: networks, Adam, normalisers
  std::vector<double> weight;                 // scalarisation weight, obj_dim entries, sum 1 [-]
  uint32_t iterations = 0;                    // iterations to run [-]
  uint32_t global_iteration_offset = 0;       // global index j of the first iteration [-]
  uint64_t seed = 0;                          // env seed of the task [-]
  std::vector<uint32_t> snapshot_iterations;  // 1-based iterations whose state comes back (the last always does)
  bool feedback_policy = false;               // every feedback carries the state
  MopgConfig config;                          // the learner's settings; total_iterations: T_total of the lr decay
};

}  // namespace pgmorl_learner
