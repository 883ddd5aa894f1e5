// Converter between the evolution's core types and pgmorl_msgs (the evolution package's only place
// that knows both): a task's result (Task action) and a published front (ParetoFront).
// fromMsg() checks sizes once, at the boundary, and throws std::invalid_argument
// ("pgmorl_evolution::fromMsg: ...") naming the field and both numbers.
#pragma once

#include <pgmorl_evolution/front_report.h>
#include <pgmorl_evolution/run.h>
#include <pgmorl_msgs/ParetoFront.h>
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
}  // namespace pgmorl_evolution
