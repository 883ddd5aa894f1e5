#include <pgmorl_sim/conversions.h>

#include <sstream>
#include <stdexcept>
#include <utility>

#include <pgmorl/ros/conversions.h>

namespace pgmorl_sim
{
namespace
{
void setHeader(const Trajectory& in, pgmorl_msgs::TrajectoryBatch& out)
{
  out.num_envs = static_cast<uint32_t>(in.num_envs);
  out.steps_per_env = static_cast<uint32_t>(in.steps_per_env);
  out.obs_dim = static_cast<uint32_t>(in.obs_dim);
  out.act_dim = static_cast<uint32_t>(in.act_dim);
  out.obj_dim = static_cast<uint32_t>(in.obj_dim);
  pgmorl::toMsg(in.obs_stats, out.obs_stats);
}

template <typename V>
void checkSize(const V& v, size_t n, const char* field)
{
  if (v.size() != n)
  {
    std::ostringstream os;
    os << "pgmorl_sim::fromMsg: TrajectoryBatch." << field << " has " << v.size() << " values, expected " << n;
    throw std::invalid_argument(os.str());
  }
}

// Checks every array of the message against its declared sizes before anything is taken.
void checkBatch(const pgmorl_msgs::TrajectoryBatch& in)
{
  const size_t n = static_cast<size_t>(in.num_envs) * in.steps_per_env;
  checkSize(in.observations, n * in.obs_dim, "observations");
  checkSize(in.actions, n * in.act_dim, "actions");
  checkSize(in.log_probs, n, "log_probs");
  checkSize(in.rewards, n * in.obj_dim, "rewards");
  checkSize(in.terminated, n, "terminated");
  checkSize(in.truncated, n, "truncated");
  checkSize(in.unstable, n, "unstable");
  checkSize(in.final_observations, static_cast<size_t>(in.num_envs) * in.obs_dim, "final_observations");
  checkSize(in.episode_objectives, in.episode_lengths.size() * in.obj_dim, "episode_objectives");
}

void checkEvaluation(const pgmorl_msgs::Evaluate::Response& in)
{
  if (in.mean_objectives.empty())
    throw std::invalid_argument("pgmorl_sim::fromMsg: Evaluate.mean_objectives is empty");
  if (in.episode_lengths.empty())
    throw std::invalid_argument("pgmorl_sim::fromMsg: Evaluate.episode_lengths is empty (no episode)");
  std::ostringstream os;
  const size_t n = in.episode_lengths.size() * in.mean_objectives.size();
  if (in.episode_objectives.size() != n)
  {
    os << "pgmorl_sim::fromMsg: Evaluate.episode_objectives has " << in.episode_objectives.size()
       << " values, expected " << n << " (" << in.episode_lengths.size() << " episodes x "
       << in.mean_objectives.size() << " objectives)";
    throw std::invalid_argument(os.str());
  }
}

void setSizes(const pgmorl_msgs::TrajectoryBatch& in, Trajectory& out)
{
  out.num_envs = static_cast<int>(in.num_envs);
  out.steps_per_env = static_cast<int>(in.steps_per_env);
  out.obs_dim = static_cast<int>(in.obs_dim);
  out.act_dim = static_cast<int>(in.act_dim);
  out.obj_dim = static_cast<int>(in.obj_dim);
  out.obs_stats = pgmorl::fromMsg(in.obs_stats, static_cast<int>(in.obs_dim));
}

// Copies (Move = false) or moves (Move = true) the per-step arrays, which have the same names and
// element types in Trajectory and TrajectoryBatch.
template <bool Move, typename T>
decltype(auto) pass(T& x)
{
  if constexpr (Move)
    return std::move(x);
  else
    return static_cast<const T&>(x);
}

template <bool Move, typename In, typename Out>
void transferArrays(In& in, Out& out)
{
  out.observations = pass<Move>(in.observations);
  out.actions = pass<Move>(in.actions);
  out.log_probs = pass<Move>(in.log_probs);
  out.rewards = pass<Move>(in.rewards);
  out.terminated = pass<Move>(in.terminated);
  out.truncated = pass<Move>(in.truncated);
  out.unstable = pass<Move>(in.unstable);
  out.final_observations = pass<Move>(in.final_observations);
  out.episode_objectives = pass<Move>(in.episode_objectives);
  out.episode_lengths = pass<Move>(in.episode_lengths);
}

template <bool Move, typename In, typename Out>
void transferEvaluation(In& in, Out& out)
{
  out.mean_objectives = pass<Move>(in.mean_objectives);
  out.episode_objectives = pass<Move>(in.episode_objectives);
  out.episode_lengths = pass<Move>(in.episode_lengths);
}
}  // namespace

void toMsg(const Trajectory& in, pgmorl_msgs::TrajectoryBatch& out)
{
  setHeader(in, out);
  transferArrays<false>(in, out);
}

void toMsg(Trajectory&& in, pgmorl_msgs::TrajectoryBatch& out)
{
  setHeader(in, out);
  transferArrays<true>(in, out);
}

void fromMsg(const pgmorl_msgs::TrajectoryBatch& in, Trajectory& out)
{
  checkBatch(in);
  setSizes(in, out);
  transferArrays<false>(in, out);
}

void fromMsg(pgmorl_msgs::TrajectoryBatch&& in, Trajectory& out)
{
  checkBatch(in);
  setSizes(in, out);
  transferArrays<true>(in, out);
}

void toMsg(const EvalResult& in, pgmorl_msgs::Evaluate::Response& out)
{
  transferEvaluation<false>(in, out);
  out.server_seconds = in.sim_seconds;
}

void toMsg(EvalResult&& in, pgmorl_msgs::Evaluate::Response& out)
{
  transferEvaluation<true>(in, out);
  out.server_seconds = in.sim_seconds;
}

void fromMsg(const pgmorl_msgs::Evaluate::Response& in, EvalResult& out)
{
  checkEvaluation(in);
  transferEvaluation<false>(in, out);
  out.sim_seconds = in.server_seconds;
}

void fromMsg(pgmorl_msgs::Evaluate::Response&& in, EvalResult& out)
{
  checkEvaluation(in);
  transferEvaluation<true>(in, out);
  out.sim_seconds = in.server_seconds;
}
}  // namespace pgmorl_sim
