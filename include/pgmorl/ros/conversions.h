// Converter between the core's policy types and pgmorl_msgs (the only place that knows both).
// Every fromMsg() checks sizes and finiteness once, at the boundary, and throws
// std::invalid_argument("pgmorl::fromMsg: ...") naming the field and both numbers.
#pragma once

#include <string>

#include <pgmorl/actor_policy.h>
#include <pgmorl/network.h>
#include <pgmorl/policy_state.h>
#include <pgmorl/running_stats.h>
#include <pgmorl_msgs/ActorPolicy.h>
#include <pgmorl_msgs/PolicyState.h>
#include <pgmorl_msgs/RunningStats.h>

namespace pgmorl
{
// Copies mean, var (dim entries each) and count into msg (bit-exact).
void toMsg(const RunningMeanStd& in, pgmorl_msgs::RunningStats& out);
// Rebuilds running statistics; throws if mean/var lengths differ, are not expected_dim
// (when expected_dim >= 0), contain non-finite values, var < 0 or count is not finite and > 0.
RunningMeanStd fromMsg(const pgmorl_msgs::RunningStats& in, int expected_dim = -1);

// Copies the whole policy state (shape, both networks, Adam moments and step, lr, both normalisers).
void toMsg(const PolicyState& in, pgmorl_msgs::PolicyState& out);
// Rebuilds a policy state; every array must have the length its shape implies (adam_m/v: actor then
// critic), every value must be finite; throws std::invalid_argument naming the field and both numbers.
PolicyState fromMsg(const pgmorl_msgs::PolicyState& in);

// Shape declared by a message (obs_dim, act_dim, obj_dim, hidden_dim); throws if any is 0.
NetShape shapeOf(const pgmorl_msgs::PolicyState& in);

// Copies the actor view (shape, actor parameters, observation statistics; bit-exact).
void toMsg(const ActorPolicy& in, pgmorl_msgs::ActorPolicy& out);
// Rebuilds an actor view; throws std::invalid_argument naming the field and both numbers when a
// dimension is 0, actor_params does not have GaussianActor::numParams(shape) finite values, or
// obs_stats does not fit obs_dim.
ActorPolicy fromMsg(const pgmorl_msgs::ActorPolicy& in);
// Same, for a simulator: the message's dimensions (hidden included) must also equal `expected`'s,
// checked first so that the message names the dimension that differs.
ActorPolicy fromMsg(const pgmorl_msgs::ActorPolicy& in, const NetShape& expected);
}  // namespace pgmorl
