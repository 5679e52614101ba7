#pragma once
// The RobotModel of a compiled MuJoCo model (the single source of truth): the subtree of the root
// body, its hinge and slide joints with their limits, its collision geoms as shapes. Groups and
// the end effector come from the model's custom texts "group/<name>" and "end_effector"; velocity
// and acceleration limits from its custom numerics "velocity_limit/<joint>" and
// "acceleration_limit/<joint>".

#include <set>
#include <string>
#include <string_view>

#include <mujoco/mujoco.h>

#include "porthos/planning/robot_model.hpp"

namespace porthos::planning {

// `skip`: bodies (with their subtrees) that are not the robot, such as an object it holds.
RobotModel robot_model_from_mujoco(const mjModel& model, std::string_view root_body = "base_link",
                                   const std::set<std::string>& skip = {});

// <custom><numeric name=...> value, or `fallback` when the model does not define it.
double mujoco_numeric(const mjModel& model, std::string_view name, double fallback);

// Setpoint and trajectory acceleration limit of a joint without a custom numeric: not in the data
// sheet; chosen well inside what the servo torques can give on the arm's inertia.
double default_acceleration_limit(std::string_view joint);

}  // namespace porthos::planning
