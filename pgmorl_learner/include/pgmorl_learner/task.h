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

// One snapshot a task returns: after `iteration` (1-based; 0: the policy as sent, evaluated only).
struct TaskSnapshot {
  uint32_t iteration = 0;                // iteration within the task [-]
  uint32_t global_iteration = 0;         // global index j of that iteration [-]
  std::vector<double> objectives;        // its evaluation, obj_dim values [objective units]
  std::vector<uint32_t> episode_lengths; // of the evaluation episodes [steps]
  pgmorl::PolicyState policy;            // the full state after the iteration
};

// Where a learner's time on one task went (pgmorl_msgs/TaskTiming, field for field).
struct TaskTimes {
  double wall = 0, setup = 0, rollout = 0, sim_rollout = 0, physics = 0, policy = 0;  // [s]
  double update = 0, eval = 0, sim_eval = 0, feedback = 0;                           // [s]
  uint64_t eval_steps = 0;     // env steps of the evaluation episodes [steps]
  uint32_t wide_rollouts = 0;  // rollouts stepped on more than one thread [-]
};

// What an MOPG task gives back: the result of the pgmorl_msgs/Task action without ROS (the META
// fields are meta_msg.h's). A failed or preempted task keeps what it had done.
struct TaskOutcome {
  uint64_t task_id = 0;
  bool success = false;
  std::string message;
  std::vector<TaskSnapshot> snapshots;  // the requested ones and the last, in iteration order
  uint64_t env_steps = 0;               // rollout steps consumed [steps]
  TaskTimes timing;
};

}  // namespace pgmorl_learner
