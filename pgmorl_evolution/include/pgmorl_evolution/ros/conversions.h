// Converter between the evolution's core types and pgmorl_msgs (the evolution package's only place
// that knows both): a task's result (Task action), a published front (ParetoFront) and the ~pick
// service's request and answer (PickPolicy), and a parameter tree in the config loader's types.
// fromMsg() checks sizes once, at the boundary, and throws std::invalid_argument
// ("pgmorl_evolution::fromMsg: ...") naming the field and both numbers.
#pragma once

#include <xmlrpcpp/XmlRpcValue.h>

#include <pgmorl_evolution/config.h>
#include <pgmorl_evolution/front_report.h>
#include <pgmorl_evolution/pick.h>
#include <pgmorl_evolution/run.h>
#include <pgmorl_evolution/run_loop.h>
#include <pgmorl_msgs/GenerationStats.h>
#include <pgmorl_msgs/ParetoFront.h>
#include <pgmorl_msgs/PickPolicy.h>
#include <pgmorl_msgs/TaskAction.h>

namespace pgmorl_evolution
{
// Snapshot i (0-based) becomes iteration i + 1 with global iteration first_global_iteration + i,
// its objectives and full policy state; env_steps copied. task_id, success and message are the
// sender's to set.
void toMsg(const TaskResult& in, pgmorl_msgs::TaskResult& out, uint32_t first_global_iteration = 0);
// Every snapshot's objectives and policy state, in message order; throws if a snapshot lacks its
// policy state or the state does not convert (pgmorl::fromMsg).
TaskResult fromMsg(const pgmorl_msgs::TaskResult& in);

// Every field but the header (its stamp is the publisher's).
void toMsg(const FrontReport& in, pgmorl_msgs::ParetoFront& out);
// Throws if a point's objectives (or a non-empty weight) do not have one value per objective name,
// or the reference point has another length.
FrontReport fromMsg(const pgmorl_msgs::ParetoFront& in);

// A finished stage's statistics (every field but the header): the run's counters after it and the
// stage's report (GenerationStats.generation is the stage, num_generations the schedule's).
void toMsg(const Run& run, const StageReport& r, pgmorl_msgs::GenerationStats& out);

// The request as PickArchive takes it: a tolerance of 0 means the default (the service's
// documented "0 = 0.05"). PickArchive::pick checks the values.
PickRequest fromMsg(const pgmorl_msgs::PickPolicy::Request& in);
// Every field of the answer; message as the pick says it (the service prefixes failures).
void toMsg(const PickResult& in, pgmorl_msgs::PickPolicy::Response& out);

// A parameter (sub)tree of the master as the strict config loader reads a YAML file (a value of
// another XML-RPC type becomes a string of its XML).
ConfigValue fromXmlRpc(XmlRpc::XmlRpcValue& v);
}  // namespace pgmorl_evolution
