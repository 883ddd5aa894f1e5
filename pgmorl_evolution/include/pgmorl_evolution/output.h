#pragma once
// The reference's per-stage text output (implementation_facts §11.1), so its plotting scripts
// read our runs: <root>/<I>/ with I = cumulative PPO iterations at the end of the stage.
#include <string>

#include "pgmorl_evolution/evolution.h"

namespace pgmorl_evolution {

// Writes, for the stage evo has just finished (call right after Evolution::finishStage):
//   ep/objs.txt             archive objectives, one per line, comma-separated, 6 decimals
//   population/objs.txt     population objectives
//   population/optgraph.txt node count; "w1,..;f1,..;parent" per node (weights L2-normalised);
//                           member count; one node id per member
//   elites/elites.txt       objectives of the parents chosen for the NEXT stage
//   elites/weights.txt      their weights (sum 1)
//   elites/predictions.txt  their predicted objectives (PGMORL only)
//   elites/offsprings.txt   objectives of every snapshot of the stage just finished, task by task
// Returns the stage folder. Throws std::runtime_error naming the path on an I/O failure.
std::string writeStageFiles(const std::string& root, const Evolution& evo);

}  // namespace pgmorl_evolution
