// rostest client of learner_node (see learner_node.test): a small MO-Hopper-v2 task through the
// sim_node-backed learner checked against hand-computed facts (iterations, learning rates, Adam
// steps, env steps), the same task on the in-process learner giving bit-identical snapshots,
// invalid goals REJECTED with messages naming both numbers (or the limit), goals for another
// problem rejected, the goal limits at their boundaries, a goal of 0 iterations that only evaluates,
// and cancellation; META goals (a train and an adapt task) on both learners equal to
// pgmorl_learner::runMetaTask in this process, and bad META goals rejected with their reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>

#include <actionlib/client/simple_action_client.h>
#include <ros/ros.h>

#include <pgmorl/policy_state.h>
#include <pgmorl/ros/conversions.h>
#include <pgmorl_learner/config_msg.h>
#include <pgmorl_learner/meta_msg.h>
#include <pgmorl_msgs/TaskAction.h>
#include <pgmorl_sim/rollout.h>

#include "learner_server.h"
#include <pgmorl_sim/sim_server.h>
#include <pgmorl_sim/sim_node_params.h>

namespace
{
using Client = actionlib::SimpleActionClient<pgmorl_msgs::TaskAction>;
using State = actionlib::SimpleClientGoalState;

pgmorl::NetShape hopperShape()
{
  pgmorl::NetShape s;
  s.obs_dim = 11;
  s.act_dim = 3;
  s.obj_dim = 2;
  return s;
}

pgmorl_msgs::TaskGoal smallGoal(uint32_t iterations, uint32_t total)
{
  pgmorl_msgs::TaskGoal g;
  g.task_id = 7;
  pgmorl::toMsg(pgmorl::PolicyState::fresh(hopperShape(), 3), g.policy);
  g.weight = {0.5, 0.5};
  g.iterations = iterations;
  g.global_iteration_offset = 0;
  g.total_iterations = total;
  g.seed = 1;
  g.snapshot_iterations = {1};
  // the learner's settings travel with the task (the learner section of a config file)
  g.config = pgmorl_learner::toMsg(pgmorl_learner::MopgConfig());
  g.config.steps_per_env = 64;
  g.config.num_envs = 2;
  return g;
}

struct TaskRun
{
  State state = State::LOST;
  std::string text;  // the goal status text
  pgmorl_msgs::TaskResult result;
  std::vector<pgmorl_msgs::TaskFeedback> feedback;
};

// Feedback of one goal, shared with the client's callback: a feedback message may arrive on the
// spinner thread after runGoal returned, so the callback owns what it writes to.
struct FeedbackLog
{
  std::mutex mu;
  std::vector<pgmorl_msgs::TaskFeedback> feedback;
  size_t size()
  {
    std::lock_guard<std::mutex> lock(mu);
    return feedback.size();
  }
};

// Sends the goal, collects all feedback and waits for the end. cancel_after > 0: cancels the goal
// once that many feedback messages arrived.
TaskRun runGoal(Client& client, const pgmorl_msgs::TaskGoal& goal, double timeout = 120.0, size_t cancel_after = 0)
{
  TaskRun run;
  const auto log = std::make_shared<FeedbackLog>();
  client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                  [log](const pgmorl_msgs::TaskFeedbackConstPtr& fb) {
                    std::lock_guard<std::mutex> lock(log->mu);
                    log->feedback.push_back(*fb);
                  });
  if (cancel_after > 0)
  {
    const ros::Time start = ros::Time::now();
    while (ros::ok() && (ros::Time::now() - start).toSec() < timeout && log->size() < cancel_after)
      ros::Duration(0.01).sleep();
    client.cancelGoal();
  }
  EXPECT_TRUE(client.waitForResult(ros::Duration(timeout)));
  run.state = client.getState();
  run.text = client.getState().getText();
  if (client.getResult())
    run.result = *client.getResult();
  ros::Duration(0.1).sleep();  // late feedback messages
  std::lock_guard<std::mutex> lock(log->mu);
  run.feedback = log->feedback;
  return run;
}

template <typename T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b)
{
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

Client& serviceLearner()
{
  static Client c("/learner_node/task", true);
  return c;
}
Client& inProcessLearner()
{
  static Client c("/learner_inproc/task", true);
  return c;
}

TaskRun g_service_run;  // the small task on the sim_node-backed learner (used by two tests)
}  // namespace

TEST(LearnerNode, WrongWeightLengthIsRejected)
{
  pgmorl_msgs::TaskGoal g = smallGoal(2, 10);
  g.weight = {0.2, 0.3, 0.5};
  const TaskRun run = runGoal(serviceLearner(), g);
  EXPECT_EQ(run.state, State::REJECTED) << run.state.toString();
  EXPECT_FALSE(run.result.success);
  EXPECT_EQ(run.result.task_id, 7u);
  EXPECT_TRUE(run.feedback.empty());
  const std::string& m = run.result.message;
  EXPECT_NE(m.find("weight has 3 entries"), std::string::npos) << m;
  EXPECT_NE(m.find("2 objectives"), std::string::npos) << m;
  EXPECT_EQ(run.text, m);  // the status text carries the same message
}

TEST(LearnerNode, OtherInvalidGoalsAreRejected)
{
  auto expectRejected = [](const pgmorl_msgs::TaskGoal& g, std::initializer_list<const char*> parts) {
    const TaskRun run = runGoal(serviceLearner(), g);
    EXPECT_EQ(run.state, State::REJECTED) << run.state.toString();
    for (const char* part : parts)
      EXPECT_NE(run.result.message.find(part), std::string::npos) << "'" << part << "' not in " << run.result.message;
  };
  pgmorl_msgs::TaskGoal g = smallGoal(2, 10);
  g.weight = {1.2, -0.2};
  expectRejected(g, {"weight[1]", "-0.2"});
  g = smallGoal(2, 10);
  g.weight = {0.5, 0.6};
  expectRejected(g, {"sums to 1.1"});
  g = smallGoal(0, 10);
  expectRejected(g, {"snapshot iteration 1 is outside 1..0"});
  g = smallGoal(2, 10);
  g.global_iteration_offset = 9;
  expectRejected(g, {"9 + 2 = 11", "total_iterations 10"});
  g = smallGoal(2, 10);
  pgmorl_msgs::PolicyState ant;
  pgmorl::NetShape s = hopperShape();
  s.obs_dim = 27;
  pgmorl::toMsg(pgmorl::PolicyState::fresh(s, 1), g.policy);
  expectRejected(g, {"obs_dim is 27", "11"});
  g = smallGoal(2, 10);
  g.policy.critic_params.pop_back();
  expectRejected(g, {"critic_params"});
  g = smallGoal(2, 10);
  g.snapshot_iterations = {3};
  expectRejected(g, {"snapshot iteration 3"});
}

TEST(LearnerNode, GoalsForAnotherProblemAreRejected)
{
  // Hopper-v2's sizes, but the goal says it is for another problem: refused before any size check
  pgmorl_msgs::TaskGoal g = smallGoal(1, 10);
  g.problem = "MO-Walker2d-v2";
  const TaskRun run = runGoal(serviceLearner(), g);
  EXPECT_EQ(run.state, State::REJECTED) << run.state.toString();
  EXPECT_FALSE(run.result.success);
  EXPECT_NE(run.result.message.find("goal is for problem MO-Walker2d-v2"), std::string::npos) << run.result.message;
  EXPECT_NE(run.result.message.find("this learner trains MO-Hopper-v2"), std::string::npos) << run.result.message;
  g.problem = "MO-Hopper-v3";  // same obs/act dims, three objectives: the name is checked first
  g.weight = {0.2, 0.3, 0.5};
  EXPECT_NE(runGoal(inProcessLearner(), g).result.message.find("goal is for problem MO-Hopper-v3"), std::string::npos);
  // the learner's own problem is accepted
  g = smallGoal(1, 10);
  g.problem = "MO-Hopper-v2";
  const TaskRun own = runGoal(serviceLearner(), g);
  EXPECT_EQ(own.state, State::SUCCEEDED) << own.result.message;
}

TEST(LearnerNode, OversizedGoalsAreRejected)
{
  // the node's default limits (docs/NODES.md): nothing is allocated for these goals
  auto expectRejected = [](const pgmorl_msgs::TaskGoal& g, std::initializer_list<const char*> parts) {
    const TaskRun run = runGoal(serviceLearner(), g);
    EXPECT_EQ(run.state, State::REJECTED) << run.state.toString() << " " << run.result.message;
    EXPECT_TRUE(run.feedback.empty());
    for (const char* part : parts)
      EXPECT_NE(run.result.message.find(part), std::string::npos) << "'" << part << "' not in " << run.result.message;
  };
  pgmorl_msgs::TaskGoal g = smallGoal(2, 10);
  g.config.steps_per_env = 200000000;
  g.config.num_envs = 4;
  expectRejected(g, {"200000000 x 4 = 800000000 steps", "MiB of rollout and update buffers", "~max_batch_mib 2048"});
  g = smallGoal(2, 10);
  g.config.steps_per_env = 1u << 31;
  g.config.num_envs = 2;  // 2^32 steps: 0 as a 32-bit product
  expectRejected(g, {"= 4294967296 steps", "more than the learner's limit of 2147483647"});
  g = smallGoal(2, 10);
  g.config.num_envs = 100000;
  expectRejected(g, {"num_envs is 100000", "~max_envs 64"});
  g = smallGoal(2, 10);
  g.config.steps_per_env = 4;
  expectRejected(g, {"4 x 2 = 8 steps", "fewer than the 32 minibatches"});
  g = smallGoal(2, 4000000000u);
  expectRejected(g, {"total_iterations is 4000000000", "~max_iterations 100000"});
  g = smallGoal(100001, 200000);
  expectRejected(g, {"iterations is 100001", "~max_iterations 100000"});
  // every one of 10000 iterations as a snapshot: ~1.2 GB of policy states, more than roscpp delivers
  g = smallGoal(10000, 10000);
  g.snapshot_iterations.clear();
  for (uint32_t i = 1; i <= 10000; ++i)
    g.snapshot_iterations.push_back(i);
  expectRejected(g, {"the result's 10000 snapshots", "~max_result_mib 512"});
}

TEST(LearnerNode, GoalLimitsHoldAtTheirBoundaries)
{
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo("MO-Hopper-v2");
  pgmorl_learner::LearnerServerParams limits;
  limits.problem = info.name;
  limits.max_batch_mib = 1;
  limits.max_result_mib = 1;
  limits.max_iterations = 20;
  // rollout memory: the largest batch of 1 MiB at the learner's per-step bytes (their measured
  // truth is checked in test_mopg_memory) passes, one step more does not
  const uint64_t per_step = pgmorl_learner::batchBytesPerStep(hopperShape(), 32);
  pgmorl_msgs::TaskGoal g = smallGoal(1, 10);
  g.config.num_envs = 1;
  g.config.steps_per_env = static_cast<uint32_t>((uint64_t(1) << 20) / per_step);
  EXPECT_EQ(pgmorl_learner::validateGoal(g, info, limits), "");
  ++g.config.steps_per_env;
  const std::string big = pgmorl_learner::validateGoal(g, info, limits);
  EXPECT_NE(big.find(std::to_string(g.config.steps_per_env) + " x 1 = "), std::string::npos) << big;
  EXPECT_NE(big.find("~max_batch_mib 1"), std::string::npos) << big;
  // a goal without the learner's settings is refused: the learner has no defaults of its own
  g = smallGoal(1, 10);
  g.config = pgmorl_msgs::LearnerConfig();
  EXPECT_NE(pgmorl_learner::validateGoal(g, info, limits).find("config.steps_per_env is 0"), std::string::npos);
  g = smallGoal(1, 10);
  g.config.gamma = 0.0;
  const std::string gamma = pgmorl_learner::validateGoal(g, info, limits);
  EXPECT_NE(gamma.find("config: "), std::string::npos) << gamma;
  EXPECT_NE(gamma.find("gamma must be in (0, 1]"), std::string::npos) << gamma;
  g = smallGoal(1, 10);
  g.config.eval_episodes = 0;
  EXPECT_NE(pgmorl_learner::validateGoal(g, info, limits).find("config.eval_episodes is 0"), std::string::npos);
  // envs and iterations
  limits.max_envs = 3;
  g = smallGoal(1, 10);
  g.config.num_envs = 3;
  EXPECT_EQ(pgmorl_learner::validateGoal(g, info, limits), "");
  g.config.num_envs = 4;
  EXPECT_NE(pgmorl_learner::validateGoal(g, info, limits).find("num_envs is 4, more than ~max_envs 3"),
            std::string::npos);
  g = smallGoal(20, 20);
  EXPECT_EQ(pgmorl_learner::validateGoal(g, info, limits), "");
  g = smallGoal(20, 21);
  EXPECT_NE(pgmorl_learner::validateGoal(g, info, limits).find("total_iterations is 21"), std::string::npos);
  // result: as many full snapshots as fit in 1 MiB (their size taken from a real one) pass
  pgmorl_msgs::Snapshot snap;
  pgmorl::toMsg(pgmorl::PolicyState::fresh(hopperShape(), 3), snap.policy);
  snap.objectives.resize(2);
  snap.episode_lengths.resize(1);
  const uint64_t snapshot_bytes = ros::serialization::serializationLength(snap);
  const uint32_t fit = static_cast<uint32_t>((uint64_t(1) << 20) / snapshot_bytes);
  ASSERT_GE(fit, 2u);
  ASSERT_LT(fit, 20u);
  g = smallGoal(fit, 20);
  g.snapshot_iterations.clear();
  for (uint32_t i = 1; i < fit; ++i)  // plus the last one, always returned
    g.snapshot_iterations.push_back(i);
  EXPECT_EQ(pgmorl_learner::validateGoal(g, info, limits), "");
  g.snapshot_iterations.insert(g.snapshot_iterations.end(), g.snapshot_iterations.begin(), g.snapshot_iterations.end());
  EXPECT_EQ(pgmorl_learner::validateGoal(g, info, limits), "") << "repeated snapshot iterations count once";
  g = smallGoal(fit + 1, 20);
  g.snapshot_iterations.clear();
  for (uint32_t i = 1; i <= fit; ++i)
    g.snapshot_iterations.push_back(i);
  const std::string many = pgmorl_learner::validateGoal(g, info, limits);
  EXPECT_NE(many.find("the result's " + std::to_string(fit + 1) + " snapshots"), std::string::npos) << many;
  EXPECT_NE(many.find("~max_result_mib 1"), std::string::npos) << many;
}

TEST(LearnerNode, SmallTaskThroughSimNode)
{
  const pgmorl_msgs::TaskGoal goal = smallGoal(2, 10);
  g_service_run = runGoal(serviceLearner(), goal);
  const TaskRun& run = g_service_run;
  ASSERT_EQ(run.state, State::SUCCEEDED) << run.result.message;
  EXPECT_TRUE(run.result.success);
  EXPECT_EQ(run.result.task_id, 7u);
  EXPECT_EQ(run.result.env_steps, 2u * 64u * 2u);
  // feedback after every iteration, learning rate 3e-4 * (1 - j / 10)
  ASSERT_EQ(run.feedback.size(), 2u);
  for (uint32_t i = 0; i < 2; ++i)
  {
    const pgmorl_msgs::TaskFeedback& fb = run.feedback[i];
    EXPECT_EQ(fb.task_id, 7u);
    EXPECT_EQ(fb.snapshot.iteration, i + 1);
    EXPECT_EQ(fb.snapshot.global_iteration, i);
    EXPECT_NEAR(fb.learning_rate, 3e-4 * (1.0 - i / 10.0), 1e-12);
    ASSERT_EQ(fb.snapshot.objectives.size(), 2u);
    EXPECT_TRUE(std::isfinite(fb.snapshot.objectives[0]) && std::isfinite(fb.snapshot.objectives[1]));
    ASSERT_EQ(fb.snapshot.episode_lengths.size(), 1u);
    EXPECT_GE(fb.snapshot.episode_lengths[0], 1.0);
    EXPECT_LE(fb.snapshot.episode_lengths[0], 500.0);
    EXPECT_TRUE(fb.snapshot.policy.actor_params.empty());  // feedback_policy was false
    EXPECT_TRUE(std::isfinite(fb.policy_loss) && std::isfinite(fb.value_loss));
    EXPECT_GE(fb.clip_fraction, 0.0);
    EXPECT_LE(fb.clip_fraction, 1.0);
    EXPECT_GT(fb.env_steps_per_sec, 0.0);
  }
  // result: the requested snapshot (1) and the last one (2), with full, valid policy states
  ASSERT_EQ(run.result.snapshots.size(), 2u);
  const pgmorl::PolicyState initial = pgmorl::fromMsg(goal.policy);
  for (uint32_t i = 0; i < 2; ++i)
  {
    const pgmorl_msgs::Snapshot& s = run.result.snapshots[i];
    EXPECT_EQ(s.iteration, i + 1);
    EXPECT_TRUE(sameBits(s.objectives, run.feedback[i].snapshot.objectives));
    const pgmorl::PolicyState p = pgmorl::fromMsg(s.policy);
    // 10 epochs x 32 minibatches of Adam steps per iteration
    EXPECT_EQ(p.adam_step, 320u * (i + 1));
    EXPECT_NEAR(p.learning_rate, 3e-4 * (1.0 - i / 10.0), 1e-12);
    EXPECT_FALSE(sameBits(p.actor, initial.actor));
    EXPECT_FALSE(sameBits(p.critic, initial.critic));
    // the observation statistics saw the reset batch and 64 step batches of 2 envs per iteration
    EXPECT_GT(p.obs_rms.count, 128.0 * (i + 1));
  }
}

TEST(LearnerNode, InProcessGivesTheSameResult)
{
  ASSERT_EQ(g_service_run.state, State::SUCCEEDED);
  const TaskRun run = runGoal(inProcessLearner(), smallGoal(2, 10));
  ASSERT_EQ(run.state, State::SUCCEEDED) << run.result.message;
  ASSERT_EQ(run.result.snapshots.size(), g_service_run.result.snapshots.size());
  for (size_t i = 0; i < run.result.snapshots.size(); ++i)
  {
    const pgmorl_msgs::Snapshot& a = run.result.snapshots[i];
    const pgmorl_msgs::Snapshot& b = g_service_run.result.snapshots[i];
    EXPECT_TRUE(sameBits(a.objectives, b.objectives)) << "snapshot " << i;
    EXPECT_TRUE(sameBits(a.episode_lengths, b.episode_lengths));
    EXPECT_TRUE(pgmorl::fromMsg(a.policy) == pgmorl::fromMsg(b.policy)) << "snapshot " << i;
  }
  EXPECT_EQ(run.result.env_steps, g_service_run.result.env_steps);
  ASSERT_EQ(run.feedback.size(), g_service_run.feedback.size());
  for (size_t i = 0; i < run.feedback.size(); ++i)
  {
    EXPECT_EQ(run.feedback[i].policy_loss, g_service_run.feedback[i].policy_loss);
    EXPECT_EQ(run.feedback[i].value_loss, g_service_run.feedback[i].value_loss);
    EXPECT_EQ(run.feedback[i].approx_kl, g_service_run.feedback[i].approx_kl);
  }
}

// A goal of 0 iterations only evaluates the policy it carries, as every iteration ends (the
// evolution's warm-up roots): the objectives are bit-identical to the simulator library's
// evaluation with the goal's seed, on both learners, and the state comes back unchanged.
TEST(LearnerNode, AGoalOfZeroIterationsOnlyEvaluates)
{
  pgmorl_msgs::TaskGoal goal = smallGoal(0, 10);
  goal.snapshot_iterations.clear();
  goal.config.eval_episodes = 2;
  const pgmorl::PolicyState sent = pgmorl::fromMsg(goal.policy);
  const pgmorl_sim::EvalResult truth = pgmorl_sim::evaluate(sent, "MO-Hopper-v2", 2, goal.seed);
  for (Client* c : {&serviceLearner(), &inProcessLearner()})
  {
    const TaskRun run = runGoal(*c, goal);
    ASSERT_EQ(run.state, State::SUCCEEDED) << run.result.message;
    EXPECT_EQ(run.result.env_steps, 0u);
    EXPECT_TRUE(run.feedback.empty());
    ASSERT_EQ(run.result.snapshots.size(), 1u);
    const pgmorl_msgs::Snapshot& s = run.result.snapshots[0];
    EXPECT_EQ(s.iteration, 0u);
    EXPECT_TRUE(sameBits(s.objectives, truth.mean_objectives));
    ASSERT_EQ(s.episode_lengths.size(), 2u);
    EXPECT_EQ(s.episode_lengths[0], truth.episode_lengths[0]);
    EXPECT_EQ(s.episode_lengths[1], truth.episode_lengths[1]);
    EXPECT_TRUE(pgmorl::fromMsg(s.policy) == sent);
  }
}


pgmorl_learner::MetaTaskSpec metaSpec(pgmorl_learner::MetaTaskSpec::Kind kind)
{
  pgmorl_learner::MetaTaskSpec s;
  s.kind = kind;
  s.problem = "MO-Hopper-v2";
  s.iteration = kind == pgmorl_learner::MetaTaskSpec::Kind::kTrain ? 1 : 0;
  s.index = 2;
  s.weight = { 0.3, 0.7 };
  s.policy = pgmorl::PolicyState::fresh(hopperShape(), 5);
  s.fast_batch = 2;
  s.rollout_steps = 30;
  s.steps = 1;
  const size_t batches = kind == pgmorl_learner::MetaTaskSpec::Kind::kTrain ? 2 : 1;
  for (size_t k = 0; k < batches; ++k)
  {
    s.noise_seeds.push_back(100 + k);
    s.env_seeds.push_back(200 + k);
  }
  s.eval_episodes = 1;
  s.eval_seed = 9;
  return s;
}

pgmorl_msgs::TaskGoal metaGoal(const pgmorl_learner::MetaTaskSpec& s)
{
  pgmorl_msgs::TaskGoal g;
  g.task_id = 11;
  pgmorl_learner::toGoal(s, g);
  return g;
}

void expectSameOutcome(const pgmorl_learner::MetaTaskOutcome& a, const pgmorl_learner::MetaTaskOutcome& b,
                       const std::string& what)
{
  ASSERT_EQ(a.batches.size(), b.batches.size()) << what;
  for (size_t k = 0; k < a.batches.size(); ++k)
  {
    EXPECT_TRUE(sameBits(a.batches[k].observations, b.batches[k].observations)) << what << " batch " << k;
    EXPECT_TRUE(sameBits(a.batches[k].actions, b.batches[k].actions)) << what << " batch " << k;
    EXPECT_TRUE(sameBits(a.batches[k].advantages, b.batches[k].advantages)) << what << " batch " << k;
    EXPECT_EQ(a.batches[k].mean_return, b.batches[k].mean_return) << what << " batch " << k;
  }
  EXPECT_TRUE(a.obs_rms == b.obs_rms) << what;
  EXPECT_TRUE(sameBits(a.actor, b.actor)) << what;
  EXPECT_TRUE(sameBits(a.objectives, b.objectives)) << what;
  EXPECT_EQ(a.env_steps, b.env_steps) << what;
}

TEST(LearnerNode, MetaTasksOnBothLearnersEqualTheInProcessTask)
{
  using Kind = pgmorl_learner::MetaTaskSpec::Kind;
  for (Kind kind : { Kind::kTrain, Kind::kAdapt })
  {
    const pgmorl_learner::MetaTaskSpec spec = metaSpec(kind);
    const pgmorl_learner::MetaTaskOutcome local = pgmorl_learner::runMetaTask(
        spec, pgmorl_learner::inProcessMetaBatch(spec.problem), pgmorl_learner::inProcessMetaEval(spec.problem));
    ASSERT_EQ(local.check(spec), "");
    const uint64_t batches = kind == Kind::kTrain ? 2 : 1;
    EXPECT_EQ(local.env_steps, batches * 2 * 30);
    for (Client* c : { &serviceLearner(), &inProcessLearner() })
    {
      const TaskRun run = runGoal(*c, metaGoal(spec));
      ASSERT_EQ(run.state, State::SUCCEEDED) << run.text;
      EXPECT_EQ(run.result.task_id, 11u);
      EXPECT_EQ(run.feedback.size(), batches) << "one feedback per batch";
      const pgmorl_learner::MetaTaskOutcome got = pgmorl_learner::outcomeFromResult(run.result, 11);
      EXPECT_EQ(got.check(spec), "");
      expectSameOutcome(got, local, kind == Kind::kTrain ? "train" : "adapt");
    }
  }
}

TEST(LearnerNode, BadMetaGoalsAreRejected)
{
  using Kind = pgmorl_learner::MetaTaskSpec::Kind;
  const auto rejected = [](const pgmorl_msgs::TaskGoal& g, const std::string& part) {
    const TaskRun run = runGoal(serviceLearner(), g, 30.0);
    EXPECT_EQ(run.state, State::REJECTED) << part;
    EXPECT_FALSE(run.result.success);
    EXPECT_NE(run.result.message.find(part), std::string::npos) << run.result.message;
  };
  pgmorl_learner::MetaTaskSpec s = metaSpec(Kind::kTrain);
  pgmorl_msgs::TaskGoal g = metaGoal(s);
  g.problem = "";
  rejected(g, "META goals must name their problem");
  s.env_seeds.pop_back();
  rejected(metaGoal(s), "expected one per batch (2)");
  s = metaSpec(Kind::kTrain);
  s.fast_batch = 65;
  rejected(metaGoal(s), "meta.fast_batch is 65, more than ~max_envs 64");
  s = metaSpec(Kind::kAdapt);
  s.weight = { 0.5, 0.6 };
  rejected(metaGoal(s), "weight sums to 1.1");
  s = metaSpec(Kind::kAdapt);
  s.eval_episodes = 0;
  rejected(metaGoal(s), "eval_episodes is 0");
  g = metaGoal(metaSpec(Kind::kTrain));
  g.mode = 7;
  rejected(g, "mode is 7, expected 0 (MOPG), 1 (META train) or 2 (META adapt)");
  // the result-size limit
  pgmorl_learner::LearnerServerParams limits;
  limits.max_result_mib = 1;
  s = metaSpec(Kind::kTrain);
  s.fast_batch = 64;
  s.rollout_steps = 1000;  // 2 x 64000 samples x (4 x 14 + 8) bytes = 7.8 MiB
  const std::string big = pgmorl_learner::validateGoal(metaGoal(s), pgmorl_sim::problemInfo("MO-Hopper-v2"), limits);
  EXPECT_NE(big.find("need 8 MiB, more than ~max_result_mib 1"), std::string::npos) << big;
}

TEST(LearnerNode, CancellationStopsCleanly)
{
  pgmorl_msgs::TaskGoal g = smallGoal(50, 50);
  g.snapshot_iterations.clear();
  const TaskRun run = runGoal(serviceLearner(), g, 120.0, 1);
  EXPECT_EQ(run.state, State::PREEMPTED) << run.result.message;
  EXPECT_FALSE(run.result.success);
  EXPECT_NE(run.result.message.find("preempted after"), std::string::npos) << run.result.message;
  EXPECT_GE(run.feedback.size(), 1u);
  EXPECT_LT(run.feedback.size(), 50u);
  // the learner still serves goals afterwards
  const TaskRun again = runGoal(serviceLearner(), smallGoal(1, 10));
  EXPECT_EQ(again.state, State::SUCCEEDED) << again.result.message;
  EXPECT_EQ(again.result.snapshots.size(), 1u);
}

TEST(LearnerNode, ANewerGoalPreemptsTheRunningOne)
{
  // a second client (as a restarted evolution_node would be) sends a goal while the first one runs:
  // the first ends PREEMPTED at an iteration boundary with the snapshots so far, the newer one runs
  Client first("/learner_node/task", true), second("/learner_node/task", true);
  ASSERT_TRUE(first.waitForServer(ros::Duration(30.0)));
  ASSERT_TRUE(second.waitForServer(ros::Duration(30.0)));
  pgmorl_msgs::TaskGoal long_goal = smallGoal(50, 50);
  long_goal.snapshot_iterations.clear();
  const auto log = std::make_shared<FeedbackLog>();
  first.sendGoal(long_goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                 [log](const pgmorl_msgs::TaskFeedbackConstPtr& fb) {
                   std::lock_guard<std::mutex> lock(log->mu);
                   log->feedback.push_back(*fb);
                 });
  const ros::Time start = ros::Time::now();
  while (ros::ok() && (ros::Time::now() - start).toSec() < 60.0 && log->size() < 1)
    ros::Duration(0.01).sleep();
  ASSERT_GE(log->size(), 1u) << "the first goal never reported an iteration";
  const TaskRun newer = runGoal(second, smallGoal(2, 10));
  ASSERT_TRUE(first.waitForResult(ros::Duration(60.0)));
  EXPECT_EQ(first.getState(), State::PREEMPTED) << first.getState().getText();
  ASSERT_TRUE(first.getResult());
  EXPECT_FALSE(first.getResult()->success);
  EXPECT_LT(log->size(), 50u);
  EXPECT_EQ(newer.state, State::SUCCEEDED) << newer.result.message;
  EXPECT_TRUE(newer.result.success);
  EXPECT_EQ(newer.feedback.size(), 2u);
}

TEST(LearnerNode, SimClientReconnectsAfterTheServiceRestarts)
{
  // A SimServer in this process under /restarting_sim; its services are taken down and advertised
  // again between two rollouts, which breaks the client's persistent connections.
  pgmorl_sim::SimServerParams sp;
  sp.problem = "MO-Hopper-v2";
  sp.num_threads = 1;
  pgmorl_sim::SimServer server(sp);
  ros::NodeHandle nh("/restarting_sim");
  auto services = pgmorl_sim::advertiseSimServices(nh, server);

  pgmorl_learner::LearnerServerParams lp;
  lp.problem = "MO-Hopper-v2";
  lp.sim_node = "/restarting_sim";
  lp.service_timeout = 10.0;
  const pgmorl_sim::ProblemInfo& info = pgmorl_sim::problemInfo("MO-Hopper-v2");
  pgmorl::PolicyState remote = pgmorl::PolicyState::fresh(hopperShape(), 5);
  pgmorl::PolicyState local = remote;
  pgmorl_sim::RolloutSession session("MO-Hopper-v2", 2, 9, 1);
  {
    pgmorl_learner::SimClient client(lp, info, 2, 9);
    for (int call = 0; call < 2; ++call)
    {
      if (call == 1)
      {
        for (auto& s : services)
          s.shutdown();
        services = pgmorl_sim::advertiseSimServices(nh, server);
      }
      pgmorl_sim::Trajectory got, expected;
      client.rollout(remote, 50, 30 + call, got);
      session.collect(local, 50, 30 + call, expected);
      remote.obs_rms = got.obs_stats;
      EXPECT_TRUE(sameBits(got.observations, expected.observations)) << "call " << call;
      EXPECT_TRUE(sameBits(got.rewards, expected.rewards)) << "call " << call;
    }
    EXPECT_EQ(client.reconnects(), 1);
    EXPECT_EQ(client.sessionsLost(), 0);
    EXPECT_EQ(server.numSessions(), 1u);
  }
  // the client closed its session when it went away
  EXPECT_EQ(server.numSessions(), 0u);

  // a restarted node (new SimServer) no longer knows the session: the client opens a new one,
  // which starts exactly like a fresh session in process
  {
    pgmorl_learner::SimClient client(lp, info, 2, 9);
    pgmorl_sim::Trajectory got;
    client.rollout(remote, 20, 1, got);
    for (auto& s : services)
      s.shutdown();
    pgmorl_sim::SimServer restarted(sp);
    services = pgmorl_sim::advertiseSimServices(nh, restarted);
    pgmorl::PolicyState fresh_local = remote;
    client.rollout(remote, 20, 2, got);
    pgmorl_sim::RolloutSession again("MO-Hopper-v2", 2, 9, 1);
    pgmorl_sim::Trajectory expected;
    again.collect(fresh_local, 20, 2, expected);
    EXPECT_TRUE(sameBits(got.observations, expected.observations));
    EXPECT_EQ(client.reconnects(), 1);
    EXPECT_EQ(client.sessionsLost(), 1);
    EXPECT_EQ(restarted.numSessions(), 1u);
    for (auto& s : services)
      s.shutdown();
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_learner_node");
  ros::NodeHandle keep;  // keeps this node up between the tests (roscpp shuts a node down when its last NodeHandle goes)
  ros::AsyncSpinner spinner(1);
  spinner.start();
  if (!serviceLearner().waitForServer(ros::Duration(60.0)) || !inProcessLearner().waitForServer(ros::Duration(60.0)))
  {
    ADD_FAILURE() << "learner action servers did not come up";
    return 1;
  }
  return RUN_ALL_TESTS();
}
