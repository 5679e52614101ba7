#pragma once
// Driving the base along a base plan, inside the simulation thread. Two controllers:
//   smooth (default): Kanayama tracking of the plan timed within the drive's limits, so the
//     base only stops at the goal; then a short turn-drive-turn correction onto the goal pose;
//   waypoint: the thesis's executor, stopping at every path state (control::WaypointFollower).
// Cancel or abort brakes to a stop first. The pose comes from the simulation (ground truth).
//
// Thread ownership: created anywhere, then owned and updated by the simulation thread only. It
// reports through a BaseExecutionListener, called on the simulation thread; `path_index` (the
// dense-path pose it has reached) is read by the path monitor in another thread.

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "control/base_controller.hpp"
#include "control/base_tracking.hpp"
#include "execution/execution_id.hpp"
#include "execution/listener.hpp"
#include "model/robot_layout.hpp"
#include "porthos/common/names.hpp"
#include "porthos/planning/base_planner.hpp"

namespace porthos::execution {

struct BaseProgress {
  double fraction = 0.0;           // of the timed plan (smooth) or of the waypoints
  double cross_track_error = 0.0;  // m from the planned path now
  std::string phase;               // following, correcting, stopping
};

struct BaseExecutionOutcome {
  ExecutionStatus status = ExecutionStatus::succeeded;
  std::string error;
  double started_at = 0.0;           // sim time
  double duration = 0.0;             // s of simulated time, start to stopped at the goal
  double trajectory_duration = 0.0;  // s, the timed plan (smooth)
  planning::Pose2D final_pose;
  double position_error = 0.0;         // m from the goal
  double yaw_error = 0.0;              // rad
  double max_cross_track_error = 0.0;  // m from the planned path
  double rms_cross_track_error = 0.0;
  std::vector<std::string> contacts;  // "robot body/other geom" the base touched
};

using BaseExecutionListener =
    ExecutionListener<planning::Pose2D, BaseProgress, BaseExecutionOutcome>;

struct BaseExecutionSettings {
  BaseController controller = BaseController::smooth;
  planning::Pose2D goal;
  // Success means stopped this close to the goal (else the execution fails). The smooth
  // controller's final correction aims well inside them; the waypoint controller stops within
  // its own distance tolerance (3 cm) of the path's end, so its callers give it more room.
  double position_tolerance = 0.01;  // m
  double yaw_tolerance = 0.005;      // rad
  double timeout = 120.0;            // s of simulated time
  double max_v = 1.0;                // the drive's limits
  double max_omega = 1.0;
  control::TrackingGains tracking;
  control::WaypointGains waypoint;
};

class BaseExecution {
 public:
  BaseExecution(std::shared_ptr<const planning::BasePlanResult> plan,
                BaseExecutionSettings settings, std::shared_ptr<BaseExecutionListener> listener);

  // Called by the simulation before the base controller; false once finished (listener told).
  bool update(const mjModel& model, const mjData& data, const model::RobotLayout& layout,
              control::BaseController& base);
  void cancel() { cancel_requested_ = true; }
  // Brakes to a stop, then fails with `reason` (e.g. the path became blocked).
  void abort(const std::string& reason);
  // Ends it at once (a reset), as failed with `reason`.
  void abort_now(const std::string& reason);

  ExecutionId id() const { return id_; }
  const std::shared_ptr<std::atomic<std::size_t>>& path_index() const { return path_index_; }

 private:
  enum class Phase { following, correcting, stopping, done };
  planning::Twist2D follow(const planning::Pose2D& pose, double t, planning::Pose2D& desired);
  void start_correction();
  void learn_pivot(const mjData& data, const model::RobotLayout& layout, double heading);
  void measure_cross_track(const planning::Pose2D& pose);
  void check_stop_requests(double t);
  // Brakes; true once stopped and finished (or a correction started).
  bool stop(control::BaseController& base, const planning::Pose2D& pose);
  void report(const mjModel& model, double t, const planning::Pose2D& desired,
              const planning::Pose2D& pose);
  void finish(ExecutionStatus status, const std::string& error, const planning::Pose2D& pose);

  const ExecutionId id_ = next_execution_id();
  std::shared_ptr<const planning::BasePlanResult> plan_;
  BaseExecutionSettings settings_;
  std::shared_ptr<BaseExecutionListener> listener_;
  std::shared_ptr<std::atomic<std::size_t>> path_index_ =
      std::make_shared<std::atomic<std::size_t>>(0);
  Phase phase_ = Phase::following;
  std::optional<control::WaypointFollower> follower_;  // the waypoint controller
  std::optional<control::PoseStabilizer> parking_;     // the smooth controller's final correction
  bool cancel_requested_ = false;
  std::string abort_reason_;
  ExecutionStatus stop_status_ = ExecutionStatus::canceled;
  double start_time_ = -1.0;
  double now_ = 0.0;
  planning::Pose2D last_pose_;
  double last_sample_ = -1.0;
  int corrections_ = 0;
  double pivot_ = 0.0;  // m ahead of base_link the base turns about, learnt while it turns
  std::size_t hint_ = 0;
  double max_cross_track_ = 0.0;
  double sum_squared_cross_track_ = 0.0;
  std::size_t cross_track_samples_ = 0;
  std::vector<std::string> contacts_;
};

}  // namespace porthos::execution
