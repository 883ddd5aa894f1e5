// SimClient (sim_client.h): the learner's calls to a sim_node, each bounded by sim_call_timeout,
// retried after a reconnect, and its answers converted (and checked) at the boundary.
#include "sim_client.h"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

#include <pgmorl/ros/conversions.h>
#include <pgmorl_learner/sim_reply.h>
#include <pgmorl_sim/conversions.h>

#include "learner_server_util.h"

namespace pgmorl_learner
{
using detail::str;

namespace
{
const ros::M_string kNoDelay = {{"tcp_nodelay", "1"}};
}  // namespace

SimClient::SimClient(const LearnerServerParams& params, const pgmorl_sim::ProblemInfo& info, int num_envs,
                     uint64_t env_seed)
  : params_(params), info_(info), problem_(info.name), num_envs_(num_envs), env_seed_(env_seed)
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
  try  // sizes against the problem and the request, finite values: a bad answer fails the task
  {
    return evalFromMsg(std::move(srv.response), info_, srv.request.num_episodes);
  }
  catch (const std::invalid_argument& e)
  {
    throw std::runtime_error(str(params_.sim_node, "/evaluate: ", e.what()));
  }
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
}  // namespace pgmorl_learner
