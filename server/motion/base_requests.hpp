#pragma once
// From API requests to the base planner's and the base executor's settings, and base plan
// results to JSON. Throws api::ApiError (422) for values beyond the drive's limits.

#include <nlohmann/json.hpp>

#include "motion/base_execution.hpp"
#include "porthos/api/planning_requests.hpp"
#include "porthos/planning/base_planner.hpp"
#include "sim/robot_layout.hpp"

namespace porthos::motion {

// `body` (the request's JSON) tells which fields were given: the base's defaults differ from the
// arm's (timeout 30 s, collisions against the known objects only).
planning::BasePlanRequest base_plan_request(const api::PlanRequest& request, const api::Json& body,
                                            const sim::DriveLimits& limits);

nlohmann::json base_plan_result_json(const planning::BasePlanResult& result);

struct BaseExecutionRequest {
  BaseExecutionSettings settings;
  bool monitor = true;  // stop when the rest of the path becomes blocked
};
BaseExecutionRequest base_execution_request(const api::ExecuteRequest& request,
                                              const planning::BasePlanResult& plan,
                                              const sim::DriveLimits& limits);

nlohmann::json pose_json(const planning::Pose2D& pose);

}  // namespace porthos::motion
