#pragma once
// A policy as an ONNX graph, so that a robot without ROS (or without this code) can run it with any
// ONNX runtime: input "observation" [batch x obs_dim] double, output "action_mean" [batch x act_dim]
// double, computed as evaluation does - the policy's observation normaliser
// clip((x - mean) / sqrt(var + 1e-8), -10, 10), then the actor's two tanh layers and its mean
// layer (Gemm, Tanh; the log-std is left out, acting is deterministic). All in double precision:
// our own forward pass rounds the normalised observation and the weights to float, so the two agree
// to float precision, not bit for bit. The caller clips the mean to the problem's action bounds, as
// the env does. IR version 8, opset 13, written with our own protobuf encoder (no library). ROS-free.
#include <string>

#include "pgmorl/actor_policy.h"

namespace pgmorl {

// The serialised ModelProto. Throws std::invalid_argument when the policy's sizes are inconsistent.
std::string actorToOnnx(const ActorPolicy& policy, const std::string& graph_name = "pgmorl_actor");
// Writes actorToOnnx(policy) to path; std::runtime_error naming the path when it cannot be written.
void writeOnnx(const ActorPolicy& policy, const std::string& path);

}  // namespace pgmorl
