// run_policy: runs a saved policy (PolicyState file) for a few deterministic episodes and prints
// its objectives per episode, through sim_node's evaluate service (default) or in process.
//   rosrun pgmorl_sim run_policy _problem:=MO-Hopper-v3 _policy:=out/policies/12.policy [_episodes:=3]
//   roslaunch pgmorl run_policy.launch problem:=MO-Hopper-v3 policy:=...   (starts sim_node too)
// Parameters: ~problem (required), ~policy (required), ~episodes (3), ~seed (0: episode k is reset
// with seed + k), ~in_process (false), ~sim_node (/sim_node), ~service_timeout (30 s).
// Exit status: 0 done, 2 bad parameter or policy file, 3 sim_node unreachable or refusing.
#include <ros/ros.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "pgmorl/policy_state.h"
#include "pgmorl/ros/conversions.h"
#include "pgmorl/ros/params.h"
#include "pgmorl_msgs/Evaluate.h"
#include "pgmorl_sim/conversions.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

namespace {

struct BadParam : std::runtime_error { using std::runtime_error::runtime_error; };
struct SimFailed : std::runtime_error { using std::runtime_error::runtime_error; };

// One parameter (pgmorl::readParam): a missing required key or a wrong type is a BadParam naming it.
template <class T>
T param(ros::NodeHandle& pnh, const std::string& name, const T& def, bool required) {
  T v = def;
  try {
    pgmorl::readParam(pnh, name, v, required, "run_policy");
  } catch (const std::invalid_argument& e) {
    throw BadParam(e.what());
  }
  return v;
}

int run(ros::NodeHandle& pnh) {
  const std::string problem = param<std::string>(pnh, "problem", "", true);
  const std::string path = param<std::string>(pnh, "policy", "", true);
  const int episodes = param<int>(pnh, "episodes", 3, false);
  const int seed = param<int>(pnh, "seed", 0, false);
  const bool in_process = param<bool>(pnh, "in_process", false, false);
  const std::string sim = param<std::string>(pnh, "sim_node", "/sim_node", false);
  const double timeout = param<double>(pnh, "service_timeout", 30.0, false);
  if (episodes < 1) throw BadParam("~episodes must be >= 1, got " + std::to_string(episodes));
  if (seed < 0) throw BadParam("~seed must be >= 0, got " + std::to_string(seed));
  if (!(timeout > 0.0)) throw BadParam("~service_timeout must be > 0");
  const pgmorl_sim::ProblemInfo* info;
  pgmorl::PolicyState policy;
  try {
    info = &pgmorl_sim::problemInfo(problem);
    policy = pgmorl::PolicyState::load(path);
  } catch (const std::exception& e) {
    throw BadParam(e.what());
  }
  const auto& s = policy.shape;
  if (s.obs_dim != info->obs_dim || s.act_dim != info->act_dim || s.obj_dim != info->obj_dim)
    throw BadParam("policy " + path + " has dims (obs " + std::to_string(s.obs_dim) + ", act " +
                   std::to_string(s.act_dim) + ", obj " + std::to_string(s.obj_dim) + ") but " + problem + " has (obs " +
                   std::to_string(info->obs_dim) + ", act " + std::to_string(info->act_dim) + ", obj " +
                   std::to_string(info->obj_dim) + ")");

  pgmorl_sim::EvalResult r;
  if (in_process) {
    r = pgmorl_sim::evaluate(policy, problem, episodes, static_cast<uint64_t>(seed));
  } else {
    const std::string srv = sim + "/evaluate";
    if (!ros::service::waitForService(srv, ros::Duration(timeout)))
      throw SimFailed("service " + srv + " not available after " + std::to_string(timeout) + " s (is sim_node running?)");
    pgmorl_msgs::Evaluate call;
    call.request.problem = problem;
    pgmorl::toMsg(policy, call.request.policy);
    call.request.num_episodes = static_cast<uint32_t>(episodes);
    call.request.seed = static_cast<uint64_t>(seed);
    if (!ros::service::call(srv, call)) throw SimFailed("call of " + srv + " failed");
    if (!call.response.success) throw SimFailed(srv + " refused: " + call.response.message);
    try {
      pgmorl_sim::fromMsg(std::move(call.response), r);
    } catch (const std::invalid_argument& e) {
      throw SimFailed(srv + " answered an inconsistent evaluation: " + e.what());
    }
  }
  const std::vector<double>& mean = r.mean_objectives;
  const std::vector<double>& per_episode = r.episode_objectives;
  const std::vector<uint32_t>& lengths = r.episode_lengths;
  const int m = info->obj_dim;
  if (static_cast<int>(per_episode.size()) != episodes * m || static_cast<int>(lengths.size()) != episodes)
    throw SimFailed("evaluation returned " + std::to_string(per_episode.size()) + " objective values for " +
                    std::to_string(episodes) + " episodes of " + std::to_string(m) + " objectives");
  std::printf("run_policy: %s on %s (%s), seeds %d..%d\n", path.c_str(), problem.c_str(),
              in_process ? "in process" : ("via " + sim).c_str(), seed, seed + episodes - 1);
  for (int k = 0; k < episodes; ++k) {
    std::printf("episode %d seed %d length %u:", k, seed + k, lengths[k]);
    for (int j = 0; j < m; ++j) std::printf(" %s=%.17g", info->objective_names[j].c_str(), per_episode[k * m + j]);
    std::printf("\n");
  }
  std::printf("mean:");
  for (int j = 0; j < m; ++j) std::printf(" %s=%.17g", info->objective_names[j].c_str(), mean[j]);
  std::printf("\n");
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "run_policy");
  ros::NodeHandle nh, pnh("~");
  try {
    return run(pnh);
  } catch (const BadParam& e) {
    ROS_FATAL("run_policy: %s", e.what());
    return 2;
  } catch (const std::exception& e) {
    ROS_FATAL("run_policy: %s", e.what());
    return 3;
  }
}
