#pragma once
// JSON renderings of jobs (shapes in api/openapi.yaml: Job, PlanResult, BasePlanResult,
// ExecutionResult, BaseExecutionResult, TaskResult, Trace).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jobs/job.hpp"

namespace porthos::routes {

nlohmann::json job_json(const jobs::JobView& job);
// The job without its request and result (GET /v1/jobs).
nlohmann::json job_summary_json(const jobs::JobView& job);
// ?fields=... on job answers: comma-separated dotted paths to keep ("result.path_length"), or,
// with a leading '-', to leave out ("-result.trajectory,-request"). id, kind, group, status and
// created_at always come. Parsed (and refused with 400: empty, or not a job field) before any work.
struct FieldSelection {
  std::vector<std::vector<std::string>> keep, drop;
};
FieldSelection parse_fields(const std::string& fields);
nlohmann::json select_fields(const nlohmann::json& job, const FieldSelection& selection);
// Samples [offset, offset + limit) of a trace, with the total count.
nlohmann::json trace_json(const std::string& id, const jobs::Trace& trace, std::size_t offset,
                          std::size_t limit);

nlohmann::json arm_plan_json(const planning::ArmPlanResult& result);
nlohmann::json base_plan_json(const planning::BasePlanResult& result);
// A trajectory with joint names, as POST /v1/execute accepts it.
nlohmann::json trajectory_json(const planning::Trajectory& trajectory,
                               const std::vector<std::string>& joint_names);

}  // namespace porthos::routes
