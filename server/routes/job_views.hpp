#pragma once
// JSON renderings of jobs (shapes in api/openapi.yaml: Job, PlanResult, BasePlanResult,
// ExecutionResult, BaseExecutionResult, TaskResult, Trace).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jobs/job.hpp"
#include "porthos/api/job_fields.hpp"

namespace porthos::routes {

using api::FieldSelection;
using api::parse_fields;
using api::select_fields;

nlohmann::json job_json(const jobs::JobView& job);
// The job without its request and result (GET /v1/jobs).
nlohmann::json job_summary_json(const jobs::JobView& job);
// A page of a trace (Job::trace_page), with the whole trace's sample count.
nlohmann::json trace_json(const std::string& id, const jobs::Trace& page);

nlohmann::json arm_plan_json(const planning::ArmPlanResult& result);
nlohmann::json base_plan_json(const planning::BasePlanResult& result);
// A whole-body plan: the goal IK chose, the waypoints, the arm's timed trajectory and the base's
// part as a base plan (its path the turn and drive pieces), on the same clock.
nlohmann::json whole_body_plan_json(const planning::WholeBodyPlanResult& result);
// A trajectory with joint names, as POST /v1/execute accepts it.
nlohmann::json trajectory_json(const planning::Trajectory& trajectory,
                               const std::vector<std::string>& joint_names);

}  // namespace porthos::routes
