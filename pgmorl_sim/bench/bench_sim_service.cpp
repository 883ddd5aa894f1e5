// Rollout through sim_node's ROS service (persistent client, tcpNoDelay) against the same
// rollout in this process (RolloutSession, same threads, seeds and policy), both producing a
// pgmorl_sim::Trajectory. Prints per-repetition times, medians, env-steps/s and the ratio
// service / in-process throughput (target >= 0.95), and checks both give bit-identical data.
// Needs a running sim_node: roslaunch pgmorl_sim bench_sim_service.launch [problem:=...]
// Args: [--problem NAME] [--envs E] [--steps T] [--reps N] [--node /sim_node]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <ros/ros.h>

#include <pgmorl/policy_state.h>
#include <pgmorl/ros/conversions.h>
#include <pgmorl_msgs/Rollout.h>
#include <pgmorl_msgs/SimInfo.h>
#include <pgmorl_sim/conversions.h>
#include <pgmorl_sim/rollout.h>

namespace
{
double now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

template <typename T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b)
{
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool sameTrajectory(const pgmorl_sim::Trajectory& a, const pgmorl_sim::Trajectory& b)
{
  return sameBits(a.observations, b.observations) && sameBits(a.actions, b.actions) &&
         sameBits(a.log_probs, b.log_probs) && sameBits(a.rewards, b.rewards) &&
         sameBits(a.terminated, b.terminated) && sameBits(a.truncated, b.truncated) &&
         sameBits(a.final_observations, b.final_observations) &&
         sameBits(a.episode_objectives, b.episode_objectives) && a.obs_stats == b.obs_stats;
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "bench_sim_service", ros::init_options::AnonymousName);
  std::string problem = "MO-Hopper-v2", node = "/sim_node";
  int envs = 4, steps = 2048, reps = 7;
  for (int i = 1; i + 1 < argc; i += 2)
  {
    const std::string k = argv[i];
    if (k == "--problem")
      problem = argv[i + 1];
    else if (k == "--envs")
      envs = std::stoi(argv[i + 1]);
    else if (k == "--steps")
      steps = std::stoi(argv[i + 1]);
    else if (k == "--reps")
      reps = std::stoi(argv[i + 1]);
    else if (k == "--node")
      node = argv[i + 1];
    else
    {
      std::fprintf(stderr, "bench_sim_service: unknown argument %s\n", k.c_str());
      return 2;
    }
  }
  ros::NodeHandle nh;
  if (!ros::service::waitForService(node + "/rollout", ros::Duration(30.0)))
  {
    std::fprintf(stderr, "bench_sim_service: %s/rollout not available\n", node.c_str());
    return 1;
  }
  pgmorl_msgs::SimInfo info;
  if (!ros::service::call(node + "/info", info) || !info.response.success || info.response.problem != problem)
  {
    std::fprintf(stderr, "bench_sim_service: %s does not serve %s\n", node.c_str(), problem.c_str());
    return 1;
  }
  const int threads = static_cast<int>(info.response.num_threads);
  ros::ServiceClient client = nh.serviceClient<pgmorl_msgs::Rollout>(
      node + "/rollout", true, {{"tcp_nodelay", "1"}});

  pgmorl::NetShape shape;
  shape.obs_dim = static_cast<int>(info.response.obs_dim);
  shape.act_dim = static_cast<int>(info.response.act_dim);
  shape.obj_dim = static_cast<int>(info.response.obj_dim);
  const pgmorl::PolicyState fresh = pgmorl::PolicyState::fresh(shape, 1);
  pgmorl::PolicyState local = fresh, remote = fresh;
  pgmorl_sim::RolloutSession session(problem, envs, 0, threads);
  uint32_t session_id = 0;

  std::printf("bench_sim_service: %s, %d envs x %d steps = %d steps per rollout, 64-64 policy, %d threads "
              "(node and in-process), %d repetitions + 1 warm-up, alternating\n",
              problem.c_str(), envs, steps, envs * steps, threads, reps);
  std::printf("%4s %14s %14s %10s %10s\n", "rep", "in-process [s]", "service [s]", "ratio", "identical");
  std::vector<double> t_local, t_remote;
  size_t payload = 0;
  bool all_identical = true;
  for (int r = 0; r <= reps; ++r)
  {
    const uint64_t noise_seed = 1000 + static_cast<uint64_t>(r);
    pgmorl_sim::Trajectory a, b;
    double t0 = now();
    session.collect(local, steps, noise_seed, a);
    const double dl = now() - t0;

    t0 = now();
    pgmorl_msgs::Rollout srv;
    srv.request.problem = problem;
    srv.request.session_id = session_id;
    srv.request.num_envs = static_cast<uint32_t>(envs);
    srv.request.steps_per_env = static_cast<uint32_t>(steps);
    srv.request.seed = noise_seed;
    srv.request.env_seed = 0;
    pgmorl::toMsg(remote, srv.request.policy);
    if (!client.call(srv) || !srv.response.success)
    {
      std::fprintf(stderr, "bench_sim_service: rollout call failed: %s\n", srv.response.message.c_str());
      return 1;
    }
    payload = ros::serialization::serializationLength(srv.response);
    session_id = srv.response.session_id;
    pgmorl_sim::fromMsg(std::move(srv.response.batch), b);
    remote.obs_rms = b.obs_stats;
    const double dr = now() - t0;

    const bool same = sameTrajectory(a, b);
    all_identical = all_identical && same;
    std::printf("%4s %14.4f %14.4f %10.3f %10s\n", r == 0 ? "warm" : std::to_string(r).c_str(), dl, dr, dl / dr,
                same ? "yes" : "NO");
    if (r > 0)
    {
      t_local.push_back(dl);
      t_remote.push_back(dr);
    }
  }
  const double ml = median(t_local), mr = median(t_remote);
  const double n = static_cast<double>(envs) * steps;
  std::printf("median in-process %.4f s = %.0f env-steps/s; service %.4f s = %.0f env-steps/s; response %.0f KB\n",
              ml, n / ml, mr, n / mr, payload / 1024.0);
  std::printf("RATIO service/in-process throughput = %.3f (target >= 0.95) %s; trajectories identical: %s\n", ml / mr,
              ml / mr >= 0.95 ? "PASS" : "FAIL", all_identical ? "yes" : "NO");
  return all_identical ? 0 : 1;
}
