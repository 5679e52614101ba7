#pragma once
// POST /v1/plan's body, from JSON to the planning library's request of its group: parsed, the
// fields only another group reads refused, names, frames and limits resolved against the scene
// and the drive. Each throws Error for what it refuses (parse -> check, before any submit).

#include <variant>

#include "model/robot_layout.hpp"
#include "porthos/api/json_input.hpp"
#include "porthos/api/planning_requests.hpp"
#include "porthos/planning/arm_planner.hpp"
#include "porthos/planning/base_planner.hpp"
#include "porthos/planning/planning_scene.hpp"
#include "porthos/planning/whole_body_planner.hpp"

namespace porthos::routes {

// The body parsed, with the checks that need no scene: fields of another group, goals and
// fields the group does not take.
api::PlanRequest parse_plan_body(const api::Json& body);

// The planner's request of spec.group's type (`body` tells which fields were given).
using PlannerRequest = std::variant<planning::ArmPlanRequest, planning::BasePlanRequest,
                                    planning::WholeBodyPlanRequest>;
PlannerRequest planner_request(const api::PlanRequest& spec, const api::Json& body,
                               const planning::PlanningScene& scene,
                               const model::DriveLimits& drive);

}  // namespace porthos::routes
