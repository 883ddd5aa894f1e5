// Whole MOPG iterations through learner_node with rollouts and evaluations served by sim_node,
// against the same task on a learner_node running the simulator in process (same threads).
// Sends the same task (fresh policy, weight 0.5/0.5, default rollout size) to both, alternating,
// and prints wall time per goal, env-steps/s, the ratio and whether the snapshots are identical.
// Run: roslaunch pgmorl_learner bench_learner_node.launch [iterations:=3 reps:=2]
// Args: [--problem NAME] [--iterations N] [--reps R]
#include <chrono>
#include <cstdio>
#include <string>

#include <actionlib/client/simple_action_client.h>
#include <ros/ros.h>

#include <pgmorl/policy_state.h>
#include <pgmorl/ros/conversions.h>
#include <pgmorl_msgs/TaskAction.h>
#include <pgmorl_sim/env.h>

namespace
{
using Client = actionlib::SimpleActionClient<pgmorl_msgs::TaskAction>;

double now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Runs the goal to the end; returns wall seconds (negative on failure) and fills result.
double runGoal(Client& c, const pgmorl_msgs::TaskGoal& g, pgmorl_msgs::TaskResult& result)
{
  const double t0 = now();
  c.sendGoal(g);
  if (!c.waitForResult(ros::Duration(1800.0)) || c.getState() != actionlib::SimpleClientGoalState::SUCCEEDED)
    return -1.0;
  result = *c.getResult();
  return now() - t0;
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "bench_learner_node", ros::init_options::AnonymousName);
  std::string problem = "MO-Hopper-v2";
  int iterations = 3, reps = 2;
  for (int i = 1; i + 1 < argc; i += 2)
  {
    const std::string k = argv[i];
    if (k == "--problem")
      problem = argv[i + 1];
    else if (k == "--iterations")
      iterations = std::stoi(argv[i + 1]);
    else if (k == "--reps")
      reps = std::stoi(argv[i + 1]);
    else
    {
      std::fprintf(stderr, "bench_learner_node: unknown argument %s\n", k.c_str());
      return 2;
    }
  }
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  Client service("/learner_node/task", true), local("/learner_inproc/task", true);
  if (!service.waitForServer(ros::Duration(60.0)) || !local.waitForServer(ros::Duration(60.0)))
  {
    std::fprintf(stderr, "bench_learner_node: learner action servers not available\n");
    return 1;
  }
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo(problem);
  pgmorl::NetShape shape;
  shape.obs_dim = info.obs_dim;
  shape.act_dim = info.act_dim;
  shape.obj_dim = info.obj_dim;
  pgmorl_msgs::TaskGoal g;
  pgmorl::toMsg(pgmorl::PolicyState::fresh(shape, 1), g.policy);
  g.weight.assign(static_cast<size_t>(info.obj_dim), 1.0 / info.obj_dim);
  g.iterations = static_cast<uint32_t>(iterations);
  g.total_iterations = static_cast<uint32_t>(iterations);
  g.seed = 0;

  std::printf("bench_learner_node: %s, %d MOPG iterations per goal (default rollout size, update, evaluation), "
              "%d repetitions, alternating\n",
              problem.c_str(), iterations, reps);
  std::printf("%4s %16s %16s %8s %10s\n", "rep", "in-process [s]", "via sim_node [s]", "ratio", "identical");
  double sum_l = 0.0, sum_s = 0.0;
  uint64_t steps = 0;
  bool identical = true;
  for (int r = 1; r <= reps; ++r)
  {
    g.task_id = static_cast<uint64_t>(r);
    pgmorl_msgs::TaskResult rl, rs;
    const double tl = runGoal(local, g, rl);
    const double ts = runGoal(service, g, rs);
    if (tl < 0 || ts < 0)
    {
      std::fprintf(stderr, "bench_learner_node: a goal failed: %s / %s\n", rl.message.c_str(), rs.message.c_str());
      return 1;
    }
    const bool same = rl.snapshots.size() == rs.snapshots.size() && !rl.snapshots.empty() &&
                      rl.snapshots.back().objectives == rs.snapshots.back().objectives &&
                      pgmorl::fromMsg(rl.snapshots.back().policy) == pgmorl::fromMsg(rs.snapshots.back().policy);
    identical = identical && same;
    std::printf("%4d %16.3f %16.3f %8.3f %10s\n", r, tl, ts, tl / ts, same ? "yes" : "NO");
    sum_l += tl;
    sum_s += ts;
    steps = rs.env_steps;
  }
  const double n = static_cast<double>(steps) * reps;
  std::printf("total in-process %.2f s = %.0f env-steps/s; via sim_node %.2f s = %.0f env-steps/s (rollout steps, "
              "incl. update and evaluation)\n",
              sum_l, n / sum_l, sum_s, n / sum_s);
  std::printf("RATIO via-sim_node/in-process throughput = %.3f (design target >= 0.95); snapshots identical: %s\n",
              sum_l / sum_s, identical ? "yes" : "NO");
  return identical ? 0 : 1;
}
