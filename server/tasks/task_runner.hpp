#pragma once
// Pick and place tasks: jobs (kind `task`) that chain gripper commands, arm plans and executions,
// one stage at a time, on a thread of their own (planning runs on the job manager's workers and
// motion in the simulation thread, as for any plan and execution).
//
// Everything a task can be refused for is checked before it starts, so a 4xx means nothing moved:
// the object (known, free to move, graspable by the jaw), a grasp with IK solutions for the
// pre-grasp and the grasp, what the gripper holds, the surface under a place position.
//
// Out of the arm's reach from where the base stands, the task first finds a base pose from which
// it is in reach (planning/base_placement.hpp), puts the arm in its carry posture, drives there,
// and checks the arm's stages again from where the base stopped.
//
// Cancel stops the robot safely between or during the motions (an execution brakes along its
// path); a gripper stage always finishes, so the object is held or released, never in between.
//
// Thread ownership: one task runs at a time, on the runner's thread; it talks to the simulation
// only through SimLoop (commands and published snapshots) and MotionService.

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <boost/asio/thread_pool.hpp>

#include "motion/motion_service.hpp"
#include "porthos/common/result.hpp"
#include "porthos/planning/grasps.hpp"
#include "tasks/task_plan.hpp"

namespace porthos::tasks {

struct PickRequest {
  std::string object;
  // The tool centre point's pose (world) when the fingers close, fingers along its y axis;
  // default: grasps generated for the object's shape.
  std::optional<planning::Isometry> grasp;
  double force = 3.0;     // N per finger
  double timeout = 60.0;  // s of simulated time for the whole task
};

struct PlaceRequest {
  std::string object;
  std::array<double, 3> position{};  // where the object's centre ends, world frame
  double timeout = 60.0;
};

class TaskRunner {
 public:
  TaskRunner(sim::SimLoop& sim, motion::MotionService& motion, jobs::JobManager& jobs);
  ~TaskRunner();
  TaskRunner(const TaskRunner&) = delete;
  TaskRunner& operator=(const TaskRunner&) = delete;

  // Check the request (Error: unknown_object 404, holding / conflict 409, not_graspable /
  // goal_unreachable / invalid_goal 422) and start the task; blocking (IK, base placement), so
  // call them through submit().
  jobs::JobPtr pick(const PickRequest& request, nlohmann::json echo);
  jobs::JobPtr place(const PlaceRequest& request, nlohmann::json echo);

  // Runs `check_and_start` (a pick or place) on the runner's own checking thread, not the
  // server's validation pool: a base placement search may take seconds, and plan and execute
  // checks (and a running drive's path monitor) must not wait behind it. `done` gets the job or
  // the Error; at most kMaxPendingChecks wait (queue_full beyond).
  using Done = std::function<void(Result<jobs::JobPtr>)>;
  void submit(std::function<jobs::JobPtr()> check_and_start, Done done);
  static constexpr int kMaxPendingChecks = 4;

  // Cancels the running task, waits for its thread and for the checks under way.
  void stop();

 private:
  jobs::JobPtr start(const std::shared_ptr<const TaskPlan>& plan, nlohmann::json echo);
  // Error unavailable while stopping, conflict while a task runs; the second with mutex_ held.
  void check_idle();
  void refuse_unless_idle() const;
  // Error unavailable once stop() began: the base placement search checks it before each pose
  // it tries, so a stop waits for one pose's checks, not the whole search.
  void refuse_if_stopping() const;

  sim::SimLoop& sim_;
  motion::MotionService& motion_;
  jobs::JobManager& jobs_;
  TaskSettings settings_;
  std::mutex mutex_;  // guards thread_, running_
  std::thread thread_;
  jobs::JobPtr running_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> pending_checks_{0};
  boost::asio::thread_pool checks_{1};  // last: its thread uses the members above
};

}  // namespace porthos::tasks
