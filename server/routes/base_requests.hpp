#pragma once
// From API requests to the base planner's and the base executor's settings, and base plan
// results to JSON. Throws Error (422) for values beyond the drive's limits.

#include "model/robot_layout.hpp"
#include "motion/motion_service.hpp"
#include "porthos/api/planning_requests.hpp"
#include "porthos/planning/base_planner.hpp"

namespace porthos::routes {

// `body` (the request's JSON) tells which fields were given: the base's defaults differ from the
// arm's (timeout 30 s, collisions against the known objects only).
planning::BasePlanRequest base_plan_request(const api::PlanRequest& request, const api::Json& body,
                                            const model::DriveLimits& limits);

motion::BaseExecutionRequest base_execution_request(
    const api::ExecuteRequest& request, std::shared_ptr<const planning::BasePlanResult> plan,
    const model::DriveLimits& limits);

}  // namespace porthos::routes
