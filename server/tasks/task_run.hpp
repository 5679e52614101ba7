#pragma once
// Running one task's checked stages, on the task's own thread: gripper commands through the
// simulation, arm and base plans and executions through MotionService, one after another; then
// the job's end with the report of every stage.

#include <atomic>
#include <chrono>

#include "model/robot_layout.hpp"
#include "motion/motion_service.hpp"
#include "porthos/planning/base_planner.hpp"
#include "tasks/task_plan.hpp"

namespace porthos::tasks {

// How long a stopping task waits for the motion it cancelled (the simulation may be paused).
constexpr std::chrono::seconds kTaskStopWait{2};

// How fast a task drives the base (m/s), at most.
constexpr double kTaskDriveSpeed = 0.5;

// A drive stage's base plan: Reeds-Shepp curves (the base may back away from a table, and follows
// them exactly), seeded, at the task's speed within the drive's limits.
planning::BasePlanRequest task_drive_request(const planning::Pose2D& goal,
                                             const model::DriveLimits& limits);

// Runs `plan` on the calling thread until it ends, is cancelled (the job's cancel, or `stopping`)
// or times out, and ends `job` with the report.
void run_task(sim::SimLoop& sim, motion::MotionService& motion, const TaskSettings& settings,
              const std::atomic<bool>& stopping, const jobs::JobPtr& job, const TaskPlan& plan);

}  // namespace porthos::tasks
