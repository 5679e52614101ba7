#pragma once
// From POST /v1/plan with "group": "whole_body" to the planning library's request: a goal
// configuration ("pose2d" for the base, "joints" for the arm, the current joints for those not
// given) or a gripper "pose" (world or base frame: the base's frame where it stands now). The
// base's part is timed as a base plan's is (motion::default_base_plan's limits).

#include "model/robot_layout.hpp"
#include "porthos/api/planning_requests.hpp"
#include "porthos/planning/planning_scene.hpp"
#include "porthos/planning/whole_body_planner.hpp"

namespace porthos::routes {

planning::WholeBodyPlanRequest whole_body_plan_request(const api::PlanRequest& request,
                                                       const planning::PlanningScene& scene,
                                                       const model::DriveLimits& drive);

}  // namespace porthos::routes
