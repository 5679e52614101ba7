#pragma once
// Pick and place tasks: jobs (kind `task`) that chain gripper commands, arm plans and executions,
// one stage at a time, on a thread of their own (planning runs on the job manager's workers and
// motion in the simulation thread, as for any plan and execution).
//
// Everything a task can be refused for is checked before it starts, so a 4xx means nothing moved:
// the object (known, free to move, graspable by the jaw), a grasp with IK solutions for the
// pre-grasp and the grasp, what the gripper holds, the surface under a place position.
//
// Cancel stops the robot safely between or during the motions (an execution brakes along its
// path); a gripper stage always finishes, so the object is held or released, never in between.
//
// Thread ownership: one task runs at a time, on the runner's thread; it talks to the simulation
// only through SimLoop (commands and published snapshots) and MotionService.

#include <array>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "motion/motion_service.hpp"
#include "porthos/planning/grasps.hpp"

namespace porthos::tasks {

struct PickRequest {
  std::string object;
  double force = 3.0;     // N per finger
  double timeout = 60.0;  // s of simulated time for the whole task
};

struct PlaceRequest {
  std::string object;
  std::array<double, 3> position{};  // where the object's centre ends, world frame
  double timeout = 60.0;
};

// The lab's numbers (ROBOT.md section 8): approach along the fingers 0.06 m (0.04 at least), lift
// straight up after grasping; after releasing, back off along the fingers (or rise).
struct TaskSettings {
  double approach = 0.06;           // m
  double min_approach = 0.04;       // m
  double lift = 0.05;               // m above the support after grasping, and before placing
  double retreat_up = 0.08;         // m up after releasing, where backing off cannot be planned
  double approach_padding = 0.001;  // m: the open pads pass the object a few mm away
  double gripper_timeout = 3.0;     // s of simulated time for the fingers to close or open
};

struct TaskPlan;  // the checked stages of one task (task_runner.cpp)

class TaskRunner {
 public:
  TaskRunner(sim::SimLoop& sim, motion::MotionService& motion, jobs::JobManager& jobs);
  ~TaskRunner();
  TaskRunner(const TaskRunner&) = delete;
  TaskRunner& operator=(const TaskRunner&) = delete;

  // Check the request (Error: unknown_object 404, holding / conflict 409, not_graspable /
  // goal_unreachable / invalid_goal 422) and start the task; blocking (IK), so call them off
  // the I/O threads.
  jobs::JobPtr pick(const PickRequest& request, nlohmann::json echo);
  jobs::JobPtr place(const PlaceRequest& request, nlohmann::json echo);

  // Cancels the running task and waits for its thread.
  void stop();

  // How long a stopping task waits for the motion it cancelled (the simulation may be paused).
  static constexpr std::chrono::seconds kStopWait{2};

 private:
  jobs::JobPtr start(const std::shared_ptr<const TaskPlan>& plan, nlohmann::json echo);
  void run(const jobs::JobPtr& job, const TaskPlan& plan);

  sim::SimLoop& sim_;
  motion::MotionService& motion_;
  jobs::JobManager& jobs_;
  TaskSettings settings_;
  std::mutex mutex_;  // guards thread_, running_
  std::thread thread_;
  jobs::JobPtr running_;
  std::atomic<bool> stopping_{false};
};

}  // namespace porthos::tasks
