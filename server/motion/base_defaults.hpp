#pragma once
// The drive's defaults for a base plan and its execution, from the model's drive limits: one
// place for them, used by the plan and execute routes and by the tasks that drive the base.

#include <memory>

#include "model/robot_layout.hpp"
#include "motion/motion_service.hpp"
#include "porthos/planning/base_planner.hpp"

namespace porthos::motion {

// Planned speeds and the timing leave the drive this much of its limits for feedback.
constexpr double kBaseTimingShare = 0.7;

// A plan to `goal` within the drive's limits (the thesis's pi/4 rad/s turning unless the drive
// is slower), collisions with the known objects only, 2 cm around the robot.
planning::BasePlanRequest default_base_plan(const planning::Pose2D& goal,
                                            const model::DriveLimits& limits);

// The smooth controller on `plan` with the drive's limits and a timeout generous enough for the
// waypoint controller (which stops at every state), path monitoring on.
BaseExecutionRequest default_base_execution(std::shared_ptr<const planning::BasePlanResult> plan,
                                            const model::DriveLimits& limits);

}  // namespace porthos::motion
