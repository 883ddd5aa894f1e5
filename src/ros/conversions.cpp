#include <pgmorl/ros/conversions.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pgmorl
{
namespace
{
template <typename T>
bool allFinite(const std::vector<T>& v)
{
  for (const T& x : v)
    if (!std::isfinite(x))
      return false;
  return true;
}

// "" if v has n finite entries, otherwise the reason naming field and both numbers.
template <typename T>
std::string checkArray(const std::vector<T>& v, size_t n, const char* field)
{
  std::ostringstream os;
  if (v.size() != n)
    os << field << " has " << v.size() << " values, expected " << n;
  else if (!allFinite(v))
    os << field << " contains a non-finite value";
  return os.str();
}

std::string checkStats(const pgmorl_msgs::RunningStats& s, int dim, const char* field)
{
  std::ostringstream os;
  if (dim >= 0 && s.mean.size() != static_cast<size_t>(dim))
    os << field << ".mean has " << s.mean.size() << " entries, expected " << dim;
  else if (s.var.size() != s.mean.size())
    os << field << ".var has " << s.var.size() << " entries but mean has " << s.mean.size();
  else if (!allFinite(s.mean) || !allFinite(s.var))
    os << field << " contains a non-finite value";
  else if (!(std::isfinite(s.count) && s.count > 0.0))
    os << field << ".count is " << s.count << ", expected a finite value > 0";
  else
    for (double v : s.var)
      if (v < 0.0)
      {
        os << field << ".var has a negative entry " << v;
        break;
      }
  return os.str();
}

void fail(const std::string& why)
{
  throw std::invalid_argument("pgmorl::fromMsg: " + why);
}
}  // namespace

void toMsg(const RunningMeanStd& in, pgmorl_msgs::RunningStats& out)
{
  out.mean = in.mean;
  out.var = in.var;
  out.count = in.count;
}

RunningMeanStd fromMsg(const pgmorl_msgs::RunningStats& in, int expected_dim)
{
  const std::string why = checkStats(in, expected_dim, "RunningStats");
  if (!why.empty())
    fail(why);
  RunningMeanStd out(static_cast<int>(in.mean.size()));
  out.mean = in.mean;
  out.var = in.var;
  out.count = in.count;
  return out;
}

NetShape shapeOf(const pgmorl_msgs::PolicyState& in)
{
  if (in.obs_dim == 0 || in.act_dim == 0 || in.obj_dim == 0 || in.hidden_dim == 0)
  {
    std::ostringstream os;
    os << "PolicyState has a zero dimension (obs_dim " << in.obs_dim << ", act_dim " << in.act_dim
       << ", obj_dim " << in.obj_dim << ", hidden_dim " << in.hidden_dim << ")";
    fail(os.str());
  }
  NetShape s;
  s.obs_dim = static_cast<int>(in.obs_dim);
  s.act_dim = static_cast<int>(in.act_dim);
  s.obj_dim = static_cast<int>(in.obj_dim);
  s.hidden = static_cast<int>(in.hidden_dim);
  return s;
}

void toMsg(const PolicyState& in, pgmorl_msgs::PolicyState& out)
{
  out.obs_dim = static_cast<uint32_t>(in.shape.obs_dim);
  out.act_dim = static_cast<uint32_t>(in.shape.act_dim);
  out.obj_dim = static_cast<uint32_t>(in.shape.obj_dim);
  out.hidden_dim = static_cast<uint32_t>(in.shape.hidden);
  out.actor_params = in.actor;
  out.critic_params = in.critic;
  out.adam_m = in.adam_m;
  out.adam_v = in.adam_v;
  out.adam_step = in.adam_step;
  out.learning_rate = in.learning_rate;
  toMsg(in.obs_rms, out.obs_stats);
  toMsg(in.obj_rms, out.obj_stats);
}

PolicyState fromMsg(const pgmorl_msgs::PolicyState& in)
{
  const NetShape shape = shapeOf(in);
  const size_t na = GaussianActor::numParams(shape);
  const size_t nc = VectorCritic::numParams(shape);
  std::string why = checkArray(in.actor_params, na, "actor_params");
  if (why.empty())
    why = checkArray(in.critic_params, nc, "critic_params");
  if (why.empty())
    why = checkArray(in.adam_m, na + nc, "adam_m");
  if (why.empty())
    why = checkArray(in.adam_v, na + nc, "adam_v");
  if (why.empty() && !std::isfinite(in.learning_rate))
    why = "learning_rate is not finite";
  if (why.empty())
    why = checkStats(in.obs_stats, shape.obs_dim, "obs_stats");
  if (why.empty())
    why = checkStats(in.obj_stats, shape.obj_dim, "obj_stats");
  if (!why.empty())
    fail(why);
  PolicyState out;
  out.shape = shape;
  out.actor = in.actor_params;
  out.critic = in.critic_params;
  out.adam_m = in.adam_m;
  out.adam_v = in.adam_v;
  out.adam_step = in.adam_step;
  out.learning_rate = in.learning_rate;
  out.obs_rms = fromMsg(in.obs_stats, shape.obs_dim);
  out.obj_rms = fromMsg(in.obj_stats, shape.obj_dim);
  return out;
}

namespace
{
ActorPolicy actorFromMsg(const pgmorl_msgs::ActorPolicy& in, const NetShape* expected)
{
  std::ostringstream os;
  if (expected != nullptr)
  {
    if (in.obs_dim != static_cast<uint32_t>(expected->obs_dim))
      os << "policy obs_dim is " << in.obs_dim << " but the problem has " << expected->obs_dim;
    else if (in.act_dim != static_cast<uint32_t>(expected->act_dim))
      os << "policy act_dim is " << in.act_dim << " but the problem has " << expected->act_dim;
    else if (in.obj_dim != static_cast<uint32_t>(expected->obj_dim))
      os << "policy obj_dim is " << in.obj_dim << " but the problem has " << expected->obj_dim;
    else if (in.hidden_dim != static_cast<uint32_t>(expected->hidden))
      os << "policy hidden_dim is " << in.hidden_dim << ", expected " << expected->hidden;
    if (!os.str().empty())
      fail(os.str());
  }
  if (in.obs_dim == 0 || in.act_dim == 0 || in.obj_dim == 0 || in.hidden_dim == 0)
  {
    os << "ActorPolicy has a zero dimension (obs_dim " << in.obs_dim << ", act_dim " << in.act_dim << ", obj_dim "
       << in.obj_dim << ", hidden_dim " << in.hidden_dim << ")";
    fail(os.str());
  }
  ActorPolicy out;
  out.shape.obs_dim = static_cast<int>(in.obs_dim);
  out.shape.act_dim = static_cast<int>(in.act_dim);
  out.shape.obj_dim = static_cast<int>(in.obj_dim);
  out.shape.hidden = static_cast<int>(in.hidden_dim);
  std::string why = checkArray(in.actor_params, GaussianActor::numParams(out.shape), "actor_params");
  if (why.empty())
    why = checkStats(in.obs_stats, out.shape.obs_dim, "obs_stats");
  if (!why.empty())
    fail(why);
  out.actor = in.actor_params;
  out.obs_rms = fromMsg(in.obs_stats, out.shape.obs_dim);
  return out;
}
}  // namespace

void toMsg(const ActorPolicy& in, pgmorl_msgs::ActorPolicy& out)
{
  out.obs_dim = static_cast<uint32_t>(in.shape.obs_dim);
  out.act_dim = static_cast<uint32_t>(in.shape.act_dim);
  out.obj_dim = static_cast<uint32_t>(in.shape.obj_dim);
  out.hidden_dim = static_cast<uint32_t>(in.shape.hidden);
  out.actor_params = in.actor;
  toMsg(in.obs_rms, out.obs_stats);
}

ActorPolicy fromMsg(const pgmorl_msgs::ActorPolicy& in)
{
  return actorFromMsg(in, nullptr);
}

ActorPolicy fromMsg(const pgmorl_msgs::ActorPolicy& in, const NetShape& expected)
{
  return actorFromMsg(in, &expected);
}
}  // namespace pgmorl
