#pragma once
// Plans and executions as jobs, without HTTP: requests are validated on the validation pool (so a
// bad goal is refused at once even while every planning worker is busy), planned on the job
// manager's workers, and executed in the simulation thread. Routes and tasks both use it.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <boost/asio/thread_pool.hpp>
#include <nlohmann/json.hpp>

#include "execution/base_execution.hpp"
#include "jobs/job_manager.hpp"
#include "perception/octomap_service.hpp"
#include "porthos/common/result.hpp"
#include "porthos/planning/arm_planner.hpp"
#include "porthos/planning/base_planner.hpp"
#include "sim/sim_loop.hpp"

namespace porthos::motion {

// An arm trajectory to follow; `joint_names` name its columns.
struct ArmExecutionRequest {
  planning::Trajectory trajectory;
  std::vector<std::string> joint_names;
  // The plan the trajectory comes from, if any: its path is re-checked against the world as it
  // is when the execution starts.
  std::shared_ptr<const planning::ArmPlanResult> plan;
};

struct BaseExecutionRequest {
  std::shared_ptr<const planning::BasePlanResult> plan;
  execution::BaseExecutionSettings settings;
  bool monitor = true;  // stop when the rest of the path becomes blocked
};

class MotionService {
 public:
  // The job, queued or started, or the Error that refused it.
  using Accepted = std::function<void(Result<jobs::JobPtr>)>;

  MotionService(sim::SimLoop& sim, perception::OctomapService& octomap, jobs::JobManager& jobs,
                boost::asio::thread_pool& validation);

  // The planners' view of the world now: the latest state and OctoMap.
  planning::PlanningScenePtr planning_scene() const;

  // Validates on the validation pool (Error 422 when refused), then queues a plan job. `echo` is
  // the request as the job shows it.
  void plan_arm(planning::PlanningScenePtr scene, planning::ArmPlanRequest request,
                nlohmann::json echo, const Accepted& accepted);
  void plan_base(planning::PlanningScenePtr scene, planning::BasePlanRequest request,
                 nlohmann::json echo, const Accepted& accepted);
  void plan_whole_body(planning::PlanningScenePtr scene, planning::WholeBodyPlanRequest request,
                       nlohmann::json echo, const Accepted& accepted);

  // Starts an execution in the simulation thread. Refused with Error start_mismatch when the
  // robot is not where the motion starts (position, and the base's heading), plan_stale when a
  // plan's path now collides with the world (objects added, the base moved, the OctoMap updated
  // since planning; checked unpadded), arm_busy / base_busy when one runs already.
  void execute_arm(ArmExecutionRequest request, nlohmann::json echo, const Accepted& accepted);
  void execute_base(const BaseExecutionRequest& request, nlohmann::json echo,
                    const Accepted& accepted);
  // Both halves of a whole-body plan in one job, started in the same simulation step: the checks
  // of execute_arm's start and execute_base's, and plan_stale when its path now collides (checked
  // with 2 mm of padding); no path monitor while it runs (the base's monitor checks one arm
  // posture).
  void execute_whole_body(const std::shared_ptr<const planning::WholeBodyPlanResult>& plan,
                          nlohmann::json echo, const Accepted& accepted);

  // Runs `work` on the validation pool, at most kMaxPendingValidations waiting (Error queue_full
  // at once beyond); an Error (or any exception, as internal) `work` throws goes to `failed`.
  void post_checked(std::function<void()> work, std::function<void(const Error&)> failed);

  // Requests accepted by post_checked and not finished yet (the one being checked among them).
  int pending_validations() const { return pending_validations_->load(); }

  jobs::JobManager& jobs() { return jobs_; }
  sim::SimLoop& sim() { return sim_; }

  // Joint-space distance (rad) the arm may be from a trajectory's start.
  static constexpr double kArmStartTolerance = 0.05;
  // Distance (m) and heading difference (rad) the base may be from a base plan's start.
  static constexpr double kBaseStartTolerance = 0.10;
  static constexpr double kBaseStartHeadingTolerance = 0.35;
  // Requests waiting for validation at most (Error queue_full beyond).
  static constexpr int kMaxPendingValidations = 64;

 private:
  void start_arm(ArmExecutionRequest request, std::vector<std::size_t> joints, nlohmann::json echo,
                 const Accepted& accepted);
  void start_whole_body(const std::shared_ptr<const planning::WholeBodyPlanResult>& plan,
                        std::vector<std::size_t> joints, nlohmann::json echo,
                        const Accepted& accepted);
  void start_base_monitor(const jobs::JobPtr& job, const BaseExecutionRequest& request,
                          execution::ExecutionId id,
                          std::shared_ptr<std::atomic<std::size_t>> path_index);

  sim::SimLoop& sim_;
  perception::OctomapService& octomap_;
  jobs::JobManager& jobs_;
  boost::asio::thread_pool& validation_;
  std::shared_ptr<std::atomic<int>> pending_validations_ = std::make_shared<std::atomic<int>>(0);
};

}  // namespace porthos::motion
