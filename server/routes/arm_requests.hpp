#pragma once
// From API requests to the planning library's types for the arm, and plan results to JSON.
// Throws Error (422) for names and frames the robot does not have.

#include "porthos/api/planning_requests.hpp"
#include "porthos/planning/arm_planner.hpp"
#include "porthos/planning/planning_scene.hpp"

namespace porthos::routes {

planning::CollisionOptions collision_options(const api::CollisionSpec& spec);

// A gripper pose in the robot's root frame.
planning::Isometry pose_in_root(const api::PoseSpec& pose, const planning::PlanningScene& scene);

planning::ArmPlanRequest arm_plan_request(const api::PlanRequest& request,
                                          const planning::PlanningScene& scene);

// `joints` by name over the current configuration; 422 for unknown or non-group joints.
planning::JointVector with_joints(const planning::PlanningScene& scene,
                                  const std::map<std::string, double>& joints,
                                  const std::vector<int>& allowed);

}  // namespace porthos::routes
