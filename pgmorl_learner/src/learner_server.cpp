#include "learner_server.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <pgmorl/ros/conversions.h>
#include <pgmorl/weights.h>
#include <pgmorl_learner/config_msg.h>
#include <pgmorl_learner/meta_msg.h>
#include <pgmorl_learner/conversions.h>
#include <pgmorl_sim/conversions.h>
#include <pgmorl_sim/rollout.h>

namespace pgmorl_learner
{
namespace
{
template <typename... Args>
std::string str(const Args&... args)
{
  std::ostringstream os;
  (os << ... << args);
  return os.str();
}

const ros::M_string kNoDelay = {{"tcp_nodelay", "1"}};

std::string formatVector(const std::vector<double>& v)
{
  std::ostringstream os;
  os << "(";
  for (size_t i = 0; i < v.size(); ++i)
    os << (i ? ", " : "") << v[i];
  os << ")";
  return os.str();
}

// bytes rounded up to whole MiB
uint64_t mib(uint64_t bytes)
{
  return (bytes + (uint64_t(1) << 20) - 1) >> 20;
}

// Physical memory of this machine [MiB]; 0 if unknown.
uint64_t physicalMib()
{
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0)
    return 0;
  return (static_cast<uint64_t>(pages) * static_cast<uint64_t>(page)) >> 20;
}
}  // namespace

std::string LearnerServerParams::validate() const
{
  if (problem.empty())
    return "problem is empty";
  if (!in_process && sim_node.empty())
    return "sim_node is empty (needed unless in_process is true)";
  if (num_threads < 1 || num_threads > 256)
    return str("num_threads is ", num_threads, ", expected 1..256");
  if (!(service_timeout > 0.0) || !std::isfinite(service_timeout))
    return str("service_timeout is ", service_timeout, ", expected finite and > 0");
  if (max_retries < 0)
    return str("max_retries is ", max_retries, ", expected >= 0");
  if (!(sim_call_timeout > 0.0) || !std::isfinite(sim_call_timeout))
    return str("sim_call_timeout is ", sim_call_timeout, ", expected finite and > 0");
  if (max_envs < 1 || max_envs > kMaxEnvs)
    return str("max_envs is ", max_envs, ", expected 1..", kMaxEnvs);
  if (max_iterations < 1)
    return str("max_iterations is ", max_iterations, ", expected >= 1");
  const uint64_t memory = physicalMib();
  if (max_batch_mib < 1)
    return str("max_batch_mib is ", max_batch_mib, ", expected >= 1");
  if (memory > 0 && static_cast<uint64_t>(max_batch_mib) > memory)
    return str("max_batch_mib is ", max_batch_mib, ", more than this machine's ", memory, " MiB of memory");
  if (max_result_mib < 1 || max_result_mib > kMaxResultMib)
    return str("max_result_mib is ", max_result_mib, ", expected 1..", kMaxResultMib,
               " (roscpp drops messages over 10^9 bytes)");
  return "";
}

// ---------------- SimClient ----------------

SimClient::SimClient(const LearnerServerParams& params, const pgmorl_sim::ProblemInfo& info, int num_envs,
                     uint64_t env_seed)
  : params_(params), problem_(info.name), num_envs_(num_envs), env_seed_(env_seed)
{
  rollout_client_ = nh_.serviceClient<pgmorl_msgs::Rollout>(params_.sim_node + "/rollout", true, kNoDelay);
  eval_client_ = nh_.serviceClient<pgmorl_msgs::Evaluate>(params_.sim_node + "/evaluate", true, kNoDelay);
}

SimClient::~SimClient()
{
  if (session_id_ == 0 || timed_out_)
    return;  // after a timeout the node may still be hung: the next goal closes the session
  pgmorl_msgs::Rollout srv;
  srv.request.problem = problem_;
  srv.request.session_id = session_id_;
  srv.request.num_envs = static_cast<uint32_t>(num_envs_);
  srv.request.steps_per_env = 0;
  srv.request.close_session = true;
  std::string why;
  try
  {
    if (rollout_client_.isValid() && timedCall(rollout_client_, params_.sim_node + "/rollout", srv) &&
        srv.response.success)
      return;
    why = srv.response.message;
  }
  catch (const std::exception& e)
  {
    why = e.what();
  }
  ROS_WARN("learner: could not close session %u on %s: %s", session_id_, params_.sim_node.c_str(), why.c_str());
}

template <typename Srv>
bool SimClient::timedCall(ros::ServiceClient& client, const std::string& service, Srv& srv)
{
  // roscpp service calls have no timeout: the call runs on a helper thread and is waited for.
  // Everything the helper touches lives in `c`, which it co-owns, so it may outlive this call.
  struct Call
  {
    std::mutex mu;
    std::condition_variable cv;
    bool done = false;
    bool ok = false;
    ros::ServiceClient client;
    Srv srv;
  };
  auto c = std::make_shared<Call>();
  c->client = client;
  c->srv = std::move(srv);
  std::thread helper([c] {
    const bool ok = c->client.call(c->srv);
    std::lock_guard<std::mutex> lk(c->mu);
    c->ok = ok;
    c->done = true;
    c->cv.notify_all();
  });
  {
    std::unique_lock<std::mutex> lk(c->mu);
    if (c->cv.wait_for(lk, std::chrono::duration<double>(params_.sim_call_timeout), [&] { return c->done; }))
    {
      lk.unlock();
      helper.join();
      srv = std::move(c->srv);
      return c->ok;
    }
  }
  // Dropping the connection makes roscpp cancel the pending call, so the helper normally returns
  // at once; one that does not is left to finish on its own.
  timed_out_ = true;
  client.shutdown();
  client = ros::ServiceClient();
  bool returned = false;
  {
    std::unique_lock<std::mutex> lk(c->mu);
    returned = c->cv.wait_for(lk, std::chrono::seconds(5), [&] { return c->done; });
  }
  if (returned)
    helper.join();
  else
    helper.detach();
  throw std::runtime_error(str("service ", service, " did not answer within ~sim_call_timeout = ",
                               params_.sim_call_timeout, " s (sim_node hung or stopped?); connection dropped"));
}

template <typename Srv>
void SimClient::call(ros::ServiceClient& client, const std::string& name, Srv& srv)
{
  const std::string service = params_.sim_node + "/" + name;
  for (int attempt = 0;; ++attempt)
  {
    if (client.isValid() && timedCall(client, service, srv))
      return;
    if (attempt >= params_.max_retries)
      throw std::runtime_error(str("service ", service, " failed after ", attempt, " reconnect attempts"));
    ROS_WARN("learner: call to %s failed, reconnecting (attempt %d of %d)", service.c_str(), attempt + 1,
             params_.max_retries);
    if (!ros::service::waitForService(service, ros::Duration(params_.service_timeout)))
      continue;
    client = nh_.serviceClient<Srv>(service, true, kNoDelay);
    ++reconnects_;
  }
}

void SimClient::rollout(const pgmorl::ActorPolicy& policy, int steps_per_env, uint64_t noise_seed,
                        pgmorl_sim::Trajectory& out)
{
  pgmorl_msgs::Rollout srv;
  srv.request.problem = problem_;
  srv.request.session_id = session_id_;
  srv.request.num_envs = static_cast<uint32_t>(num_envs_);
  srv.request.steps_per_env = static_cast<uint32_t>(steps_per_env);
  srv.request.seed = noise_seed;
  srv.request.env_seed = env_seed_;
  pgmorl::toMsg(policy, srv.request.policy);
  const int reconnects_before = reconnects_;
  call(rollout_client_, "rollout", srv);
  if (!srv.response.success && session_id_ != 0 && reconnects_ > reconnects_before)
  {
    // the sim_node came back without our session (restarted): continue on a new session, whose
    // envs start new episodes
    ROS_WARN("learner: %s lost session %u (%s); opening a new one", params_.sim_node.c_str(), session_id_,
             srv.response.message.c_str());
    srv.request.session_id = 0;
    session_id_ = 0;
    ++sessions_lost_;
    call(rollout_client_, "rollout", srv);
  }
  if (!srv.response.success)
    throw std::runtime_error(str(params_.sim_node, "/rollout: ", srv.response.message));
  session_id_ = srv.response.session_id;
  pgmorl_sim::fromMsg(std::move(srv.response.batch), out);
  out.sim_seconds = srv.response.server_seconds;
  out.physics_seconds = srv.response.physics_seconds;
  out.policy_seconds = srv.response.policy_seconds;
  out.threads = static_cast<int>(std::max<uint32_t>(1, srv.response.num_threads));
}

pgmorl_sim::EvalResult SimClient::evaluate(const pgmorl::ActorPolicy& policy, int episodes, uint64_t seed)
{
  pgmorl_msgs::Evaluate srv;
  srv.request.problem = problem_;
  pgmorl::toMsg(policy, srv.request.policy);
  srv.request.num_episodes = static_cast<uint32_t>(episodes);
  srv.request.seed = seed;
  call(eval_client_, "evaluate", srv);
  if (!srv.response.success)
    throw std::runtime_error(str(params_.sim_node, "/evaluate: ", srv.response.message));
  pgmorl_sim::EvalResult r;
  r.mean_objectives = std::move(srv.response.mean_objectives);
  r.episode_objectives = std::move(srv.response.episode_objectives);
  r.episode_lengths = std::move(srv.response.episode_lengths);
  r.sim_seconds = srv.response.server_seconds;
  return r;
}

void SimClient::closeSessions(std::vector<uint32_t>& ids)
{
  while (!ids.empty())
  {
    pgmorl_msgs::Rollout srv;
    srv.request.problem = problem_;
    srv.request.session_id = ids.back();
    srv.request.steps_per_env = 0;
    srv.request.close_session = true;
    call(rollout_client_, "rollout", srv);
    if (srv.response.success)
      ROS_INFO("learner: closed session %u left open on %s by a timed-out call", ids.back(),
               params_.sim_node.c_str());
    else
      ROS_WARN("learner: session %u left open on %s by a timed-out call: %s", ids.back(), params_.sim_node.c_str(),
               srv.response.message.c_str());
    ids.pop_back();
  }
}

// ---------------- goal validation ----------------

std::string validateMetaGoal(const pgmorl_msgs::TaskGoal& goal, const pgmorl_sim::ProblemInfo& info,
                             const LearnerServerParams& limits)
{
  if (goal.problem != info.name)
    return str("goal is for problem '", goal.problem, "' but this learner trains ", info.name,
               " (META goals must name their problem)");
  MetaTaskSpec spec;
  try
  {
    spec = specFromGoal(goal);
  }
  catch (const std::exception& e)
  {
    return e.what();
  }
  const std::string why = spec.check(info);
  if (!why.empty())
    return "meta: " + why;
  if (spec.fast_batch > limits.max_envs)
    return str("meta.fast_batch is ", spec.fast_batch, ", more than ~max_envs ", limits.max_envs);
  // the result of a train task: every batch's observations, actions (float) and advantages (double)
  const uint64_t rows = static_cast<uint64_t>(spec.fast_batch) * static_cast<uint64_t>(spec.rollout_steps);
  const uint64_t per_row = 4 * static_cast<uint64_t>(info.obs_dim + info.act_dim) + 8;
  const uint64_t result_bytes = spec.kind == MetaTaskSpec::Kind::kTrain
                                    ? static_cast<uint64_t>(spec.steps + 1) * rows * per_row
                                    : ros::serialization::serializationLength(goal.policy);
  if (result_bytes > (static_cast<uint64_t>(limits.max_result_mib) << 20))
    return str("the META result's ", spec.steps + 1, " batches of ", rows, " samples need ", mib(result_bytes),
               " MiB, more than ~max_result_mib ", limits.max_result_mib);
  return "";
}

std::string validateGoal(const pgmorl_msgs::TaskGoal& goal, const pgmorl_sim::ProblemInfo& info,
                         const LearnerServerParams& limits, LearnerTask* task)
{
  if (isMetaGoal(goal))
    return validateMetaGoal(goal, info, limits);
  if (goal.mode != pgmorl_msgs::TaskGoal::MODE_MOPG)
    return str("mode is ", static_cast<int>(goal.mode), ", expected 0 (MOPG), 1 (META train) or 2 (META adapt)");
  // problems of equal sizes (HalfCheetah and Walker2d) are told apart only by the name
  if (!goal.problem.empty() && goal.problem != info.name)
    return str("goal is for problem ", goal.problem, " but this learner trains ", info.name);
  const pgmorl_msgs::PolicyState& p = goal.policy;
  if (p.obs_dim != static_cast<uint32_t>(info.obs_dim))
    return str("policy obs_dim is ", p.obs_dim, " but ", info.name, " has obs_dim ", info.obs_dim);
  if (p.act_dim != static_cast<uint32_t>(info.act_dim))
    return str("policy act_dim is ", p.act_dim, " but ", info.name, " has act_dim ", info.act_dim);
  if (p.obj_dim != static_cast<uint32_t>(info.obj_dim))
    return str("policy obj_dim is ", p.obj_dim, " but ", info.name, " has ", info.obj_dim, " objectives");
  if (goal.weight.size() != static_cast<size_t>(info.obj_dim))
    return str("weight has ", goal.weight.size(), " entries but ", info.name, " has ", info.obj_dim, " objectives");
  const std::string weight_error = pgmorl::preferenceWeightError(goal.weight, goal.weight.size());
  if (!weight_error.empty())
    return weight_error;
  const uint64_t max_iterations = static_cast<uint64_t>(limits.max_iterations);
  // iterations 0: evaluate the goal's policy only (one snapshot of iteration 0, its state unchanged)
  if (goal.iterations > max_iterations)
    return str("iterations is ", goal.iterations, ", more than ~max_iterations ", max_iterations);
  if (goal.total_iterations == 0)
    return "total_iterations is 0, expected > 0";
  if (goal.total_iterations > max_iterations)
    return str("total_iterations is ", goal.total_iterations, ", more than ~max_iterations ", max_iterations);
  const uint64_t last = static_cast<uint64_t>(goal.global_iteration_offset) + goal.iterations;
  if (last > goal.total_iterations)
    return str("global_iteration_offset + iterations is ", goal.global_iteration_offset, " + ", goal.iterations, " = ",
               last, ", more than total_iterations ", goal.total_iterations);
  // the learner's settings come with the goal; the sizes in 64 bits: the products outgrow int
  const pgmorl_msgs::LearnerConfig& lc = goal.config;
  const MopgConfig cfg = fromMsg(lc, goal.total_iterations);
  const uint64_t T = lc.steps_per_env;
  const uint64_t E = lc.num_envs;
  if (T == 0)
    return "config.steps_per_env is 0, expected > 0";
  if (E == 0)
    return "config.num_envs is 0, expected > 0";
  if (E > static_cast<uint64_t>(limits.max_envs))
    return str("config.num_envs is ", E, ", more than ~max_envs ", limits.max_envs);
  if (lc.minibatches == 0)
    return "config.minibatches is 0, expected > 0";
  if (lc.eval_episodes == 0 || lc.eval_episodes > 1000)
    return str("config.eval_episodes is ", lc.eval_episodes, ", expected 1..1000");
  const uint64_t batch = T * E;
  const std::string sizes = str("steps_per_env x num_envs = ", T, " x ", E, " = ", batch, " steps");
  if (batch < static_cast<uint64_t>(lc.minibatches))
    return str(sizes, ", fewer than the ", lc.minibatches, " minibatches of an update");
  if (batch > static_cast<uint64_t>(MopgConfig::kMaxBatchSteps))
    return str(sizes, ", more than the learner's limit of ", MopgConfig::kMaxBatchSteps);
  try
  {
    cfg.validate();
  }
  catch (const std::exception& e)
  {
    return str("config: ", e.what());
  }
  for (uint32_t s : goal.snapshot_iterations)
    if (s < 1 || s > goal.iterations)
      return str("snapshot iteration ", s, " is outside 1..", goal.iterations);
  LearnerTask converted;
  try  // the policy state itself: parameter and statistics lengths, finite values
  {
    converted = fromMsg(goal);
  }
  catch (const std::exception& e)
  {
    return e.what();
  }
  const pgmorl::NetShape& shape = converted.policy.shape;
  // memory of one iteration; the hidden width is the goal's and bounded by its arrays now
  const uint64_t per_step = batchBytesPerStep(shape, cfg.minibatches);
  const uint64_t batch_bytes = batch * per_step;
  if (batch_bytes > (static_cast<uint64_t>(limits.max_batch_mib) << 20))
    return str(sizes, " need ", mib(batch_bytes), " MiB of rollout and update buffers (", per_step,
               " bytes per step), more than ~max_batch_mib ", limits.max_batch_mib);
  // the result: one full policy state per distinct snapshot iteration, the last one included
  // (counted in a copy of the list the sender already sent, not in anything sized by iterations)
  std::vector<uint32_t> wanted = goal.snapshot_iterations;
  wanted.push_back(goal.iterations);
  std::sort(wanted.begin(), wanted.end());
  const uint64_t snapshots =
      static_cast<uint64_t>(std::distance(wanted.begin(), std::unique(wanted.begin(), wanted.end())));
  pgmorl_msgs::Snapshot frame;  // a snapshot without its policy arrays
  frame.objectives.resize(static_cast<size_t>(info.obj_dim));
  frame.episode_lengths.resize(static_cast<size_t>(cfg.eval_episodes));
  const uint64_t snapshot_bytes =
      ros::serialization::serializationLength(frame) + ros::serialization::serializationLength(p);
  const uint64_t result_bytes = snapshots * snapshot_bytes;
  if (result_bytes > (static_cast<uint64_t>(limits.max_result_mib) << 20))
    return str("the result's ", snapshots, " snapshots of ", snapshot_bytes, " bytes need ", mib(result_bytes),
               " MiB, more than ~max_result_mib ", limits.max_result_mib);
  if (task != nullptr)
    *task = std::move(converted);
  return "";
}

// ---------------- LearnerServer ----------------

LearnerServer::LearnerServer(ros::NodeHandle& nh, const LearnerServerParams& params, const std::string& action_name)
  : params_(params)
  , info_(pgmorl_sim::problemInfo(params.problem))
  , server_(nh, action_name, [this](GoalHandle gh) { onGoal(gh); }, [this](GoalHandle gh) { onCancel(gh); }, false)
{
  const std::string why = params_.validate();
  if (!why.empty())
    throw std::invalid_argument("LearnerServer: " + why);
  if (params_.in_process)
    model_ = pgmorl_sim::loadModel(info_);
  worker_ = std::thread([this] { workerLoop(); });
  server_.start();
}

LearnerServer::~LearnerServer()
{
  {
    std::lock_guard<std::mutex> lk(mu_);
    shutdown_ = true;
    stop_running_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable())
    worker_.join();
}

void LearnerServer::onGoal(GoalHandle gh)
{
  const pgmorl_msgs::TaskGoalConstPtr goal = gh.getGoal();
  pgmorl_msgs::TaskResult result;
  result.task_id = goal->task_id;
  LearnerTask task;
  const std::string why = validateGoal(*goal, info_, params_, &task);
  if (!why.empty())
  {
    result.success = false;
    result.message = why;
    ROS_WARN("learner: task %lu rejected: %s", static_cast<unsigned long>(goal->task_id), why.c_str());
    gh.setRejected(result, why);
    return;
  }
  std::lock_guard<std::mutex> lk(mu_);
  if (pending_)
  {
    pgmorl_msgs::TaskResult old;
    old.task_id = pending_->getGoal()->task_id;
    old.message = "replaced by a newer goal before it started";
    pending_->setCanceled(old, old.message);
  }
  pending_ = gh;
  pending_task_ = std::move(task);
  if (!running_id_.empty())
    stop_running_ = true;  // a newer goal preempts the running one (SimpleActionServer semantics)
  cv_.notify_all();
}

void LearnerServer::onCancel(GoalHandle gh)
{
  std::lock_guard<std::mutex> lk(mu_);
  const std::string id = gh.getGoalID().id;
  if (pending_ && pending_->getGoalID().id == id)
  {
    pgmorl_msgs::TaskResult r;
    r.task_id = pending_->getGoal()->task_id;
    r.message = "cancelled before it started";
    pending_->setCanceled(r, r.message);
    pending_.reset();
    pending_task_ = LearnerTask();
  }
  else if (!running_id_.empty() && running_id_ == id)
  {
    stop_running_ = true;
  }
}

bool LearnerServer::stopRequested()
{
  std::lock_guard<std::mutex> lk(mu_);
  return stop_running_ || shutdown_ || !ros::ok();
}

void LearnerServer::workerLoop()
{
  for (;;)
  {
    GoalHandle gh;
    LearnerTask task;
    {
      std::unique_lock<std::mutex> lk(mu_);
      cv_.wait_for(lk, std::chrono::milliseconds(200), [this] { return shutdown_ || pending_.has_value(); });
      if (shutdown_)
        return;
      if (!pending_)
      {
        if (!ros::ok())
          return;
        continue;
      }
      gh = *pending_;
      task = std::move(pending_task_);
      pending_.reset();
      pending_task_ = LearnerTask();
      running_id_ = gh.getGoalID().id;
      stop_running_ = false;
    }
    gh.setAccepted("training");
    execute(gh, task);
    std::lock_guard<std::mutex> lk(mu_);
    running_id_.clear();
  }
}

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
  pgmorl_msgs::TaskResult result;
  result.task_id = goal->task_id;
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
    toResult(out, result);
    result.success = true;
    result.message = str("META ", spec.kind == MetaTaskSpec::Kind::kTrain ? "train" : "adapt", " task ", spec.index,
                         " (iteration ", spec.iteration, "): ", out.env_steps, " env steps");
    ROS_INFO("learner: task %lu: %s", static_cast<unsigned long>(goal->task_id), result.message.c_str());
    gh.setSucceeded(result, result.message);
  }
  catch (const Preempted& e)
  {
    result.success = false;
    result.message = e.what();
    gh.setCanceled(result, result.message);
  }
  catch (const std::exception& e)
  {
    result.success = false;
    result.message = e.what();
    ROS_WARN("learner: META task %lu aborted: %s", static_cast<unsigned long>(goal->task_id), e.what());
    gh.setAborted(result, result.message);
  }
}

void LearnerServer::execute(GoalHandle& gh, LearnerTask& task)
{
  if (isMetaGoal(*gh.getGoal()))
  {
    executeMeta(gh);
    return;
  }
  pgmorl_msgs::TaskResult result;
  result.task_id = task.task_id;
  auto abort = [&](const std::string& why) {
    result.success = false;
    result.message = why;
    ROS_WARN("learner: task %lu aborted: %s", static_cast<unsigned long>(task.task_id), why.c_str());
    gh.setAborted(result, why);
  };
  std::unique_ptr<SimClient> sim;  // outlives the try block: a timed-out client leaves a session to close later
  const auto t_task = std::chrono::steady_clock::now();
  const auto since = [](std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  pgmorl_msgs::TaskTiming& tm = result.timing;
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
    tm.setup_seconds = since(t_task);
    if (task.iterations == 0)
    {
      // the evaluation every iteration ends with, of the policy as sent (the evolution's roots)
      const auto t_eval = std::chrono::steady_clock::now();
      const pgmorl_sim::EvalResult ev = learner.evaluate();
      tm.eval_seconds = since(t_eval);
      tm.sim_eval_seconds = ev.sim_seconds;
      for (uint32_t len : ev.episode_lengths)
        tm.eval_steps += len;
      pgmorl_msgs::Snapshot snap;
      snap.iteration = 0;
      snap.global_iteration = task.global_iteration_offset;
      snap.objectives = ev.mean_objectives;
      snap.episode_lengths.assign(ev.episode_lengths.begin(), ev.episode_lengths.end());
      pgmorl::toMsg(learner.state(), snap.policy);
      ROS_INFO("learner: task %lu: evaluated the policy (%d episodes), objectives %s",
               static_cast<unsigned long>(task.task_id), cfg.eval_episodes, formatVector(ev.mean_objectives).c_str());
      result.snapshots.push_back(std::move(snap));
      result.success = true;
      result.message = str("evaluated ", cfg.eval_episodes, " episodes");
      tm.wall_seconds = since(t_task);
      gh.setSucceeded(result, result.message);
      return;
    }

    std::set<uint32_t> wanted(task.snapshot_iterations.begin(), task.snapshot_iterations.end());
    wanted.insert(task.iterations);
    for (uint32_t i = 1; i <= task.iterations; ++i)
    {
      if (stopRequested())
      {
        result.success = false;
        result.message = str("preempted after ", i - 1, " of ", task.iterations, " iterations");
        gh.setCanceled(result, result.message);  // an ACTIVE goal cancelled ends PREEMPTED
        return;
      }
      const uint32_t j = task.global_iteration_offset + i - 1;
      const IterationReport rep = learner.iterate(j);
      result.env_steps += rep.env_steps;
      tm.rollout_seconds += rep.rollout_seconds;
      tm.sim_rollout_seconds += rep.sim_rollout_seconds;
      tm.physics_seconds += rep.physics_seconds;
      tm.policy_seconds += rep.policy_seconds;
      tm.update_seconds += rep.update_seconds;
      tm.eval_seconds += rep.eval_seconds;
      tm.sim_eval_seconds += rep.sim_eval_seconds;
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
        pgmorl_msgs::Snapshot snap;
        if (task.feedback_policy)
          snap = std::move(fb.snapshot);
        else
        {
          toMsg(rep, i, snap);
          pgmorl::toMsg(learner.state(), snap.policy);
        }
        result.snapshots.push_back(std::move(snap));
      }
      tm.feedback_seconds += since(t_fb);
    }
    result.success = true;
    result.message = str("trained ", task.iterations, " iterations, ", result.env_steps, " env steps");
    if (sim && sim->reconnects() > 0)
      result.message += str(" (", sim->reconnects(), " sim_node reconnects)");
    tm.wall_seconds = since(t_task);
    gh.setSucceeded(result, result.message);
  }
  catch (const std::exception& e)
  {
    if (sim && sim->timedOut() && sim->sessionId() != 0)
      orphaned_sessions_.push_back(sim->sessionId());
    abort(e.what());
  }
}
}  // namespace pgmorl_learner
