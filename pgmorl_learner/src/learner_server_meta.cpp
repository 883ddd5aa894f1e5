// LearnerServer::executeMeta: one META task (pgmorl_learner::runMetaTask) on the worker thread,
// its batches through a sim_node (a fresh session per batch) or in process.
#include <chrono>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

#include <pgmorl_learner/conversions.h>
#include <pgmorl_learner/meta_msg.h>
#include <pgmorl_sim/rollout.h>

#include "learner_server.h"
#include "learner_server_util.h"

namespace pgmorl_learner
{
using detail::str;

namespace
{
struct Preempted : std::runtime_error
{
  using std::runtime_error::runtime_error;
};
}  // namespace

void LearnerServer::executeMeta(GoalHandle& gh)
{
  const pgmorl_msgs::TaskGoalConstPtr goal = gh.getGoal();
  try
  {
    const MetaTaskSpec spec = specFromGoal(*goal);
    uint64_t batches_done = 0;
    const auto t0 = std::chrono::steady_clock::now();
    // sign of life after every batch (the caller watches feedback for a hung learner)
    const auto feedback = [&](uint64_t steps) {
      pgmorl_msgs::TaskFeedback fb;
      fb.task_id = goal->task_id;
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      fb.env_steps_per_sec = s > 0 ? static_cast<double>(steps) / s : 0.0;
      gh.publishFeedback(fb);
    };
    MetaBatchFn batch;
    pgmorl_sim::EvalFn eval;
    if (params_.in_process)
    {
      const std::shared_ptr<const mjModel> model = model_;
      const std::string name = info_.name;
      const int threads = params_.num_threads;
      batch = [&, model, name, threads](const pgmorl::PolicyState& p, int envs, int steps, uint64_t env_seed,
                                        uint64_t noise_seed, pgmorl_sim::Trajectory& out) {
        if (stopRequested())
          throw Preempted(str("preempted after ", batches_done, " batches"));
        pgmorl_sim::RolloutSession session(name, envs, env_seed, threads, model);
        pgmorl::RunningMeanStd rms = p.obs_rms;
        session.collect(p.shape, p.actor.data(), rms, steps, noise_seed, out);
        out.obs_stats = rms;
        ++batches_done;
        feedback(batches_done * static_cast<uint64_t>(envs) * static_cast<uint64_t>(steps));
      };
      eval = [model, name](const pgmorl::ActorPolicy& p, int n, uint64_t seed) {
        return pgmorl_sim::evaluate(p, name, n, seed, model);
      };
    }
    else
    {
      // a fresh session per batch (its envs reset with the batch's env seed), closed after it
      batch = [&](const pgmorl::PolicyState& p, int envs, int steps, uint64_t env_seed, uint64_t noise_seed,
                  pgmorl_sim::Trajectory& out) {
        if (stopRequested())
          throw Preempted(str("preempted after ", batches_done, " batches"));
        SimClient sim(params_, info_, envs, env_seed);
        sim.closeSessions(orphaned_sessions_);
        try
        {
          sim.rollout(p, steps, noise_seed, out);
        }
        catch (const std::exception&)
        {
          if (sim.timedOut() && sim.sessionId() != 0)
            orphaned_sessions_.push_back(sim.sessionId());
          throw;
        }
        ++batches_done;
        feedback(batches_done * static_cast<uint64_t>(envs) * static_cast<uint64_t>(steps));
      };
      eval = [this](const pgmorl::ActorPolicy& p, int n, uint64_t seed) {
        SimClient sim(params_, info_, 1, 0);
        return sim.evaluate(p, n, seed);
      };
    }
    const MetaTaskOutcome out = runMetaTask(spec, batch, eval);
    const std::string message =
        str("META ", spec.kind == MetaTaskSpec::Kind::kTrain ? "train" : "adapt", " task ", spec.index,
            " (iteration ", spec.iteration, "): ", out.env_steps, " env steps");
    pgmorl_msgs::TaskResult result = statusResult(goal->task_id, true, message);
    toResult(out, result);
    ROS_INFO("learner: task %lu: %s", static_cast<unsigned long>(goal->task_id), message.c_str());
    gh.setSucceeded(result, message);
  }
  catch (const Preempted& e)
  {
    gh.setCanceled(statusResult(goal->task_id, false, e.what()), e.what());
  }
  catch (const std::exception& e)
  {
    ROS_WARN("learner: META task %lu aborted: %s", static_cast<unsigned long>(goal->task_id), e.what());
    gh.setAborted(statusResult(goal->task_id, false, e.what()), e.what());
  }
}
}  // namespace pgmorl_learner
