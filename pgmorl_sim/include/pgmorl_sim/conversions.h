// Converter between pgmorl_sim::Trajectory and pgmorl_msgs/TrajectoryBatch, and between
// pgmorl_sim::EvalResult and the answer of the Evaluate service (the sim package's only place that
// knows both). Copies are bit-exact; the rvalue overloads move the arrays
// instead of copying them (the source is left valid but with unspecified array contents).
#pragma once

#include <pgmorl_msgs/Evaluate.h>
#include <pgmorl_msgs/TrajectoryBatch.h>
#include <pgmorl_sim/rollout.h>

namespace pgmorl_sim
{
// Copies every field (sizes, arrays, obs_stats) into msg.
void toMsg(const Trajectory& in, pgmorl_msgs::TrajectoryBatch& out);
// Same, moving the arrays out of `in` (used by sim_node to answer without a second copy).
void toMsg(Trajectory&& in, pgmorl_msgs::TrajectoryBatch& out);
// Rebuilds a trajectory; throws std::invalid_argument("pgmorl_sim::fromMsg: ...") naming the
// array and both sizes when any array length does not fit (E, T, dims) or K episodes.
void fromMsg(const pgmorl_msgs::TrajectoryBatch& in, Trajectory& out);
// Same, moving the arrays out of `in` (used by the learner's service client).
void fromMsg(pgmorl_msgs::TrajectoryBatch&& in, Trajectory& out);

// Copies the evaluation (mean, per-episode objectives, lengths) into the service answer; success
// and message are the server's to set.
void toMsg(const EvalResult& in, pgmorl_msgs::Evaluate::Response& out);
void toMsg(EvalResult&& in, pgmorl_msgs::Evaluate::Response& out);
// Rebuilds an evaluation from a successful answer; throws std::invalid_argument("pgmorl_sim::fromMsg:
// ...") naming the array and both sizes when mean_objectives is empty, there is no episode, or
// episode_objectives is not episodes x objectives long.
void fromMsg(const pgmorl_msgs::Evaluate::Response& in, EvalResult& out);
void fromMsg(pgmorl_msgs::Evaluate::Response&& in, EvalResult& out);
}  // namespace pgmorl_sim
