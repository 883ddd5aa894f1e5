// What crosses between hosts when learners run elsewhere: the serialized sizes of the Task action's
// goal, feedback and result messages (the wrappers the actionlib topics carry) for the shapes of real
// runs, MO-Hopper-v3 and MO-Humanoid-v2 with the shipped configs (paper and quick profiles), built as
// evolution_node and learner_node build them. The policy state's size is checked against a hand count
// of the message definition (PolicyState.msg, RunningStats.msg: 4-byte length before every array and
// string), the result's against the snapshots it holds; the figures are printed for docs/RESULTS.md.
#include <gtest/gtest.h>

#include <time.h>

#include <cstdio>
#include <string>
#include <vector>

#include <actionlib_msgs/GoalStatusArray.h>
#include <pgmorl/policy_state.h>
#include <pgmorl/ros/conversions.h>
#include <pgmorl_evolution/config.h>
#include <pgmorl_evolution/ros/conversions.h>
#include <pgmorl_learner/config_msg.h>
#include <pgmorl_msgs/TaskAction.h>
#include <pgmorl_sim/env.h>
#include <ros/serialization.h>

namespace
{
using ros::serialization::serializationLength;

// floats of the actor (W1,b1,W2,b2,W_mean,b_mean,log_std) and the critic (..., W_value,b_value)
uint64_t actorFloats(int obs, int act, int h)
{
  return uint64_t(obs) * h + h + uint64_t(h) * h + h + uint64_t(h) * act + act + act;
}
uint64_t criticFloats(int obs, int obj, int h)
{
  return uint64_t(obs) * h + h + uint64_t(h) * h + h + uint64_t(h) * obj + obj;
}

// PolicyState.msg by hand: 4 uint32 dims, 4 float32 arrays, uint64 adam_step, float64 lr, and two
// RunningStats (2 float64 arrays + float64 count)
uint64_t policyBytesByHand(int obs, int act, int obj, int h)
{
  const uint64_t a = actorFloats(obs, act, h), c = criticFloats(obs, obj, h);
  const uint64_t arrays = (4 + 4 * a) + (4 + 4 * c) + 2 * (4 + 4 * (a + c));
  auto stats = [](uint64_t n) { return 2 * (4 + 8 * n) + 8; };
  return 16 + arrays + 8 + 8 + stats(obs) + stats(obj);
}

struct Traffic
{
  uint64_t policy = 0, goal = 0, feedback = 0, result = 0, task = 0, generation = 0, status = 0;
  double goal_cpu = 0, result_cpu = 0;  // evolution_node's work per task: build + serialize the goal, read the result [s]
  int iterations = 0, tasks = 0;
};

Traffic measure(const std::string& file, const std::string& profile)
{
  const pgmorl_evolution::ProblemConfig pc =
      pgmorl_evolution::loadProblemConfig(std::string(PGMORL_CONFIG_DIR) + "/" + file);
  const pgmorl_evolution::RunConfig rc = pc.run(profile);
  const auto& info = pgmorl_sim::problemInfo(pc.problem);
  const pgmorl::NetShape shape{ info.obs_dim, info.act_dim, info.obj_dim, 64 };
  const pgmorl::PolicyState st = pgmorl::PolicyState::fresh(shape, 1);
  const int iters = rc.budget.update_iterations;  // one generation's task (the warm-up's is longer)
  Traffic t;
  t.iterations = iters;
  t.tasks = rc.evolution.num_tasks;

  // the goal as evolution_node's makeGoal fills it
  pgmorl_msgs::TaskActionGoal goal;
  goal.header.frame_id = "";
  goal.goal_id.id = "/evolution_node-17-1734480000.123456789";  // actionlib's id: caller name, count, time
  pgmorl::toMsg(st, goal.goal.policy);
  goal.goal.weight.assign(static_cast<std::size_t>(info.obj_dim), 1.0 / info.obj_dim);
  goal.goal.iterations = static_cast<uint32_t>(iters);
  for (int i = 1; i <= iters; ++i)
    goal.goal.snapshot_iterations.push_back(static_cast<uint32_t>(i));
  pgmorl_learner::toMsg(rc.learner, goal.goal.config);
  goal.goal.problem = pc.problem;
  t.policy = serializationLength(goal.goal.policy);
  EXPECT_EQ(t.policy, policyBytesByHand(info.obs_dim, info.act_dim, info.obj_dim, 64)) << file;
  t.goal = serializationLength(goal);

  // one snapshot as learner_node fills it (objectives, one length per evaluation episode)
  pgmorl_msgs::Snapshot snap;
  snap.iteration = 1;
  snap.global_iteration = 1;
  snap.objectives.assign(static_cast<std::size_t>(info.obj_dim), 1234.5);
  snap.episode_lengths.assign(static_cast<std::size_t>(rc.learner.eval_episodes), 1000.0);
  pgmorl::toMsg(st, snap.policy);
  // feedback: the snapshot without the policy arrays (feedback_policy is false)
  pgmorl_msgs::TaskActionFeedback fb;
  fb.status.goal_id = goal.goal_id;
  fb.status.text = "";
  fb.feedback.snapshot = snap;
  fb.feedback.snapshot.policy = pgmorl_msgs::PolicyState();
  t.feedback = serializationLength(fb);
  // result: every iteration's snapshot with its full state
  pgmorl_msgs::TaskActionResult res;
  res.status.goal_id = goal.goal_id;
  res.result.success = true;
  res.result.message = "";
  for (int i = 0; i < iters; ++i)
    res.result.snapshots.push_back(snap);
  t.result = serializationLength(res);
  const uint64_t snap_bytes = 4 + 4 + (4 + 8 * uint64_t(info.obj_dim)) + (4 + 8 * uint64_t(rc.learner.eval_episodes)) +
                              t.policy;
  // TaskResult: task_id, success, message, snapshots (length + each), env_steps, then META's fields,
  // empty for a training task: meta_batches (length), meta_obs_stats (two empty arrays and the
  // count), meta_actor and meta_objectives (lengths)
  const uint64_t empty_meta = 4 + (4 + 4 + 8) + 4 + 4;
  // then the learner's timing: ten float64 durations, eval_steps (uint64) and wide_rollouts (uint32)
  const uint64_t timing = 10 * 8 + 8 + 4;
  EXPECT_EQ(serializationLength(res.result),
            8 + 1 + 4 + 4 + uint64_t(iters) * snap_bytes + 8 + empty_meta + timing) << file;
  // the server's status topic (actionlib publishes it at 5 Hz by default) with the one goal it holds
  actionlib_msgs::GoalStatusArray status;
  status.status_list.push_back(fb.status);
  t.status = serializationLength(status);
  t.task = t.goal + uint64_t(iters) * t.feedback + t.result;

  // evolution_node's share per task, in CPU time of this thread (best of 3; the machine may be busy):
  // the goal's policy state converted and the goal serialized; the result deserialized from its bytes
  // and converted to a TaskResult (fromMsg checks every state)
  auto cpu = [] {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  };
  auto secs = [&](double t0) { return cpu() - t0; };
  std::vector<uint8_t> gbuf(t.goal), rbuf(t.result);
  {
    ros::serialization::OStream os(rbuf.data(), static_cast<uint32_t>(rbuf.size()));
    ros::serialization::serialize(os, res);
  }
  t.goal_cpu = t.result_cpu = 1e9;
  for (int rep = 0; rep < 3; ++rep)
  {
    double t0 = cpu();
    pgmorl_msgs::TaskActionGoal g2 = goal;
    pgmorl::toMsg(st, g2.goal.policy);
    ros::serialization::OStream os(gbuf.data(), static_cast<uint32_t>(gbuf.size()));
    ros::serialization::serialize(os, g2);
    t.goal_cpu = std::min(t.goal_cpu, secs(t0));
    t0 = cpu();
    pgmorl_msgs::TaskActionResult r2;
    ros::serialization::IStream is(rbuf.data(), static_cast<uint32_t>(rbuf.size()));
    ros::serialization::deserialize(is, r2);
    const pgmorl_evolution::TaskResult tr = pgmorl_evolution::fromMsg(r2.result);
    t.result_cpu = std::min(t.result_cpu, secs(t0));
    EXPECT_EQ(tr.states.size(), static_cast<std::size_t>(iters));
    EXPECT_TRUE(tr.states.back() == st);
  }
  t.generation = uint64_t(t.tasks) * t.task;
  std::printf("%s profile %s: policy state %lu B; per task of %d iterations: goal %lu B, feedback %lu B x %d, "
              "result %lu B, total %lu B (%.2f MB); per generation of %d tasks %.1f MB; status %lu B at 5 Hz per learner; "
              "evolution_node CPU per task: goal %.2f ms, result %.1f ms\n",
              pc.problem.c_str(), profile.c_str(), (unsigned long)t.policy, iters, (unsigned long)t.goal,
              (unsigned long)t.feedback, iters, (unsigned long)t.result, (unsigned long)t.task, t.task / 1e6,
              t.tasks, t.generation / 1e6, (unsigned long)t.status, 1e3 * t.goal_cpu, 1e3 * t.result_cpu);
  return t;
}
}  // namespace

TEST(TaskTraffic, HopperAndHumanoidMessagesMatchTheHandCount)
{
  const Traffic hp = measure("hopper_v3.yaml", "paper");
  const Traffic hq = measure("hopper_v3.yaml", "quick");
  const Traffic up = measure("humanoid_v2.yaml", "paper");
  const Traffic uq = measure("humanoid_v2.yaml", "quick");
  // the result dominates: one full state per iteration; the goal is one state, feedback small
  for (const Traffic* t : { &hp, &hq, &up, &uq })
  {
    EXPECT_GT(t->result, uint64_t(t->iterations) * t->policy);
    EXPECT_LT(t->result, uint64_t(t->iterations) * (t->policy + 200));
    EXPECT_GT(t->goal, t->policy);
    EXPECT_LT(t->goal, t->policy + 1000);
    EXPECT_LT(t->feedback, 300u);
  }
  // Humanoid's state is larger by its 376 observations (first layers, normaliser)
  EXPECT_GT(up.policy, 4 * hp.policy);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
