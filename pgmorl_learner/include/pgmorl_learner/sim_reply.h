// The sim_node's evaluation answer as the learner takes it: checked against the problem and the
// request once, at the boundary, before any value reaches the learner. Header-only, like
// conversions.h.
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include <pgmorl_msgs/Evaluate.h>
#include <pgmorl_sim/conversions.h>
#include <pgmorl_sim/env.h>

namespace pgmorl_learner
{
namespace detail
{
[[noreturn]] inline void badReply(const pgmorl_sim::ProblemInfo& info, const std::string& what)
{
  throw std::invalid_argument("evaluation reply for " + info.name + ": " + what);
}

inline void checkFinite(const pgmorl_sim::ProblemInfo& info, const char* field, const std::vector<double>& v)
{
  for (size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      badReply(info, std::string(field) + "[" + std::to_string(k) + "] is " + std::to_string(v[k]) +
                         ", expected a finite value");
}
}  // namespace detail

// Rebuilds the evaluation of a successful Evaluate answer (`in.success` is the caller's to check)
// that was asked for `episodes` episodes of the problem `info`, moving its arrays. Throws
// std::invalid_argument("evaluation reply for <problem>: ...") naming the field and both numbers
// when mean_objectives does not have obj_dim values, episode_lengths does not have `episodes`
// entries, episode_objectives is not episodes x obj_dim long, an episode has no step, or a value
// (objectives, server_seconds) is not finite (server_seconds also >= 0).
inline pgmorl_sim::EvalResult evalFromMsg(pgmorl_msgs::Evaluate::Response&& in, const pgmorl_sim::ProblemInfo& info,
                                          uint32_t episodes)
{
  const size_t m = static_cast<size_t>(info.obj_dim);
  if (in.mean_objectives.size() != m)
    detail::badReply(info, "mean_objectives has " + std::to_string(in.mean_objectives.size()) + " values, expected " +
                               std::to_string(m) + " (one per objective)");
  if (in.episode_lengths.size() != episodes)
    detail::badReply(info, "episode_lengths has " + std::to_string(in.episode_lengths.size()) +
                               " entries, expected the " + std::to_string(episodes) + " episodes asked for");
  if (in.episode_objectives.size() != m * episodes)
    detail::badReply(info, "episode_objectives has " + std::to_string(in.episode_objectives.size()) +
                               " values, expected " + std::to_string(m * episodes) + " (" + std::to_string(episodes) +
                               " episodes x " + std::to_string(m) + " objectives)");
  for (size_t k = 0; k < in.episode_lengths.size(); ++k)
    if (in.episode_lengths[k] == 0)
      detail::badReply(info, "episode_lengths[" + std::to_string(k) + "] is 0, expected at least one step");
  detail::checkFinite(info, "mean_objectives", in.mean_objectives);
  detail::checkFinite(info, "episode_objectives", in.episode_objectives);
  if (!(in.server_seconds >= 0.0) || !std::isfinite(in.server_seconds))
    detail::badReply(info, "server_seconds is " + std::to_string(in.server_seconds) + ", expected finite and >= 0");
  pgmorl_sim::EvalResult out;
  pgmorl_sim::fromMsg(std::move(in), out);  // the sizes fit: the arrays move as they are
  return out;
}
}  // namespace pgmorl_learner
