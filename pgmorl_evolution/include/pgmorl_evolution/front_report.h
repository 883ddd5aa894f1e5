#pragma once
// A front of a run as it is published after a stage (the archive, or the population), with what a
// viewer needs besides the points. ROS-free; pgmorl_evolution/ros/conversions.h turns it into
// pgmorl_msgs/ParetoFront.
#include <cstdint>
#include <string>
#include <vector>

#include "pgmorl/pareto.h"
#include "pgmorl_evolution/run.h"

namespace pgmorl_evolution {

struct FrontPoint {
  int64_t policy_id = -1;
  pgmorl::Objectives objectives;  // m values [objective units]
  std::vector<double> weight;     // weight of the task that produced it (empty if the run no longer holds it)
  uint32_t generation = 0;        // stage that produced it (0 = warm-up)
};

struct FrontReport {
  uint32_t generation = 0;       // the stage just finished
  uint32_t num_generations = 0;  // generations of the whole run
  uint64_t total_env_steps = 0;
  uint64_t budget_env_steps = 0;
  std::string problem;
  std::string algorithm;
  std::vector<std::string> objective_names;
  std::vector<FrontPoint> points;
  double hypervolume = 0.0;             // of the points, reference point the origin
  double sparsity = 0.0;                // of the points
  std::vector<double> reference_point;  // m zeros
};

// The archive after `stage`, in archive order (objective 1 ascending).
FrontReport archiveReport(const Run& run, uint32_t stage);
// The population after `stage`, sorted by objective 1 ascending (HV and sparsity as of the
// population in its own order).
FrontReport populationReport(const Run& run, uint32_t stage);

}  // namespace pgmorl_evolution
