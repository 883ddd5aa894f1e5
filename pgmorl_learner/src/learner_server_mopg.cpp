// LearnerServer::execute: one MOPG task on the worker thread. The result is a TaskOutcome, put
// into the action's result by its converter (conversions.h) at every end of the task.
#include <chrono>
#include <exception>
#include <memory>
#include <set>
#include <utility>

#include <pgmorl/ros/conversions.h>
#include <pgmorl_learner/conversions.h>
#include <pgmorl_learner/meta_msg.h>
#include <pgmorl_sim/rollout.h>

#include "learner_server.h"
#include "learner_server_util.h"

namespace pgmorl_learner
{
using detail::formatVector;
using detail::str;

void LearnerServer::execute(GoalHandle& gh, LearnerTask& task)
{
  if (isMetaGoal(*gh.getGoal()))
  {
    executeMeta(gh);
    return;
  }
  TaskOutcome out;
  out.task_id = task.task_id;
  // each end of the task: the outcome so far through its converter, then the goal's state
  const auto result = [&](bool success, const std::string& message) {
    out.success = success;
    out.message = message;
    pgmorl_msgs::TaskResult r;
    toMsg(out, r);
    return r;
  };
  std::unique_ptr<SimClient> sim;  // outlives the try block: a timed-out client leaves a session to close later
  const auto t_task = std::chrono::steady_clock::now();
  const auto since = [](std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  TaskTimes& tm = out.timing;
  try
  {
    const MopgConfig& cfg = task.config;
    RolloutFn rollout;
    EvalFn eval;
    if (params_.in_process)
    {
      pgmorl_sim::InProcessSim local =
          pgmorl_sim::inProcessSim(info_.name, cfg.num_envs, task.seed, params_.num_threads, model_);
      rollout = std::move(local.rollout);
      eval = std::move(local.evaluate);
    }
    else
    {
      sim = std::make_unique<SimClient>(params_, info_, cfg.num_envs, task.seed);
      sim->closeSessions(orphaned_sessions_);
      SimClient* s = sim.get();
      rollout = [s](const pgmorl::ActorPolicy& p, int T, uint64_t seed, pgmorl_sim::Trajectory& out) {
        s->rollout(p, T, seed, out);
      };
      eval = [s](const pgmorl::ActorPolicy& p, int n, uint64_t seed) { return s->evaluate(p, n, seed); };
    }
    MopgLearner learner(cfg, std::move(task.policy), task.weight, task.seed, std::move(rollout), std::move(eval));
    tm.setup = since(t_task);
    if (task.iterations == 0)
    {
      // the evaluation every iteration ends with, of the policy as sent (the evolution's roots)
      const auto t_eval = std::chrono::steady_clock::now();
      const pgmorl_sim::EvalResult ev = learner.evaluate();
      tm.eval = since(t_eval);
      tm.sim_eval = ev.sim_seconds;
      for (uint32_t len : ev.episode_lengths)
        tm.eval_steps += len;
      TaskSnapshot snap;
      snap.iteration = 0;
      snap.global_iteration = task.global_iteration_offset;
      snap.objectives = ev.mean_objectives;
      snap.episode_lengths = ev.episode_lengths;
      snap.policy = learner.state();
      ROS_INFO("learner: task %lu: evaluated the policy (%d episodes), objectives %s",
               static_cast<unsigned long>(task.task_id), cfg.eval_episodes, formatVector(ev.mean_objectives).c_str());
      out.snapshots.push_back(std::move(snap));
      tm.wall = since(t_task);
      const std::string message = str("evaluated ", cfg.eval_episodes, " episodes");
      gh.setSucceeded(result(true, message), message);
      return;
    }

    std::set<uint32_t> wanted(task.snapshot_iterations.begin(), task.snapshot_iterations.end());
    wanted.insert(task.iterations);
    for (uint32_t i = 1; i <= task.iterations; ++i)
    {
      if (stopRequested())
      {
        const std::string message = str("preempted after ", i - 1, " of ", task.iterations, " iterations");
        gh.setCanceled(result(false, message), message);  // an ACTIVE goal cancelled ends PREEMPTED
        return;
      }
      const uint32_t j = task.global_iteration_offset + i - 1;
      const IterationReport rep = learner.iterate(j);
      out.env_steps += rep.env_steps;
      tm.rollout += rep.rollout_seconds;
      tm.sim_rollout += rep.sim_rollout_seconds;
      tm.physics += rep.physics_seconds;
      tm.policy += rep.policy_seconds;
      tm.update += rep.update_seconds;
      tm.eval += rep.eval_seconds;
      tm.sim_eval += rep.sim_eval_seconds;
      tm.eval_steps += rep.eval_steps;
      tm.wide_rollouts += rep.rollout_threads > 1 ? 1 : 0;
      const auto t_fb = std::chrono::steady_clock::now();
      ROS_INFO("learner: task %lu iteration %u/%u (j %u): rollout %.3f s, update %.3f s, evaluation %.3f s, "
               "%.0f env-steps/s, objectives %s",
               static_cast<unsigned long>(task.task_id), i, task.iterations, j, rep.rollout_seconds,
               rep.update_seconds, rep.eval_seconds, rep.env_steps_per_sec, formatVector(rep.objectives).c_str());

      pgmorl_msgs::TaskFeedback fb;
      toMsg(rep, task.task_id, i, fb);
      if (task.feedback_policy)
        pgmorl::toMsg(learner.state(), fb.snapshot.policy);
      gh.publishFeedback(fb);
      if (wanted.count(i))
      {
        TaskSnapshot snap;
        snap.iteration = i;
        snap.global_iteration = rep.global_iteration;
        snap.objectives = rep.objectives;
        snap.episode_lengths = rep.eval_lengths;
        snap.policy = learner.state();
        out.snapshots.push_back(std::move(snap));
      }
      tm.feedback += since(t_fb);
    }
    std::string message = str("trained ", task.iterations, " iterations, ", out.env_steps, " env steps");
    if (sim && sim->reconnects() > 0)
      message += str(" (", sim->reconnects(), " sim_node reconnects)");
    tm.wall = since(t_task);
    gh.setSucceeded(result(true, message), message);
  }
  catch (const std::exception& e)
  {
    if (sim && sim->timedOut() && sim->sessionId() != 0)
      orphaned_sessions_.push_back(sim->sessionId());
    ROS_WARN("learner: task %lu aborted: %s", static_cast<unsigned long>(task.task_id), e.what());
    gh.setAborted(result(false, e.what()), e.what());
  }
}
}  // namespace pgmorl_learner
