#pragma once
// Following a joint trajectory with the arm, inside the simulation thread: each step sets the
// arm PIDs' references (position, velocity, acceleration: the feedforward uses them) from the
// trajectory at the current simulated time; after its end the arm holds the last point until it
// settles. Cancelling slows the trajectory's own time down to a stop, so the arm brakes along the
// checked path (each joint braking on its own would leave it at the corners).
//
// Thread ownership: created anywhere, then owned and updated by the simulation thread only. It
// reports through an ArmExecutionListener, called on the simulation thread.

#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "control/arm_controller.hpp"
#include "execution/execution_id.hpp"
#include "execution/listener.hpp"
#include "model/robot_layout.hpp"
#include "porthos/planning/trajectory.hpp"

namespace porthos::execution {

struct ArmProgress {
  double fraction = 0.0;        // of the trajectory's duration
  double tracking_error = 0.0;  // rad, largest joint error now
};

struct ArmExecutionOutcome {
  ExecutionStatus status = ExecutionStatus::succeeded;
  std::string error;
  double started_at = 0.0;           // sim time
  double duration = 0.0;             // s of simulated time, start to settled
  double trajectory_duration = 0.0;  // s
  double goal_error = 0.0;           // rad, largest joint error at the end
  bool goal_reached = false;         // settled within the tolerance (see ArmExecution)
  double max_tracking_error = 0.0;   // rad, largest joint error while following
  double rms_tracking_error = 0.0;   // rad
  // What the moving arm touched outside the robot (MuJoCo contacts), as "arm body/other".
  std::vector<std::string> contacts;
};

using ArmExecutionListener =
    ExecutionListener<std::vector<double>, ArmProgress, ArmExecutionOutcome>;

class ArmExecution {
 public:
  // Success means settled: every joint within kSettleTolerance of the goal and slower than
  // kSettleVelocity for kSettleTime, within kSettleTimeout after the trajectory's end. (A joint
  // that merely passes through the goal while it still swings, as the light wrist does with
  // the thesis gains, is not there yet.) Otherwise the execution fails with the error it had.
  static constexpr double kSettleTolerance = 0.01;  // rad
  static constexpr double kSettleVelocity = 0.02;   // rad/s
  static constexpr double kSettleTime = 0.1;        // s
  static constexpr double kSettleTimeout = 2.0;     // s

  // `joints`: RobotLayout joint indices, one per trajectory column.
  // `settle_timeout`: how long after the trajectory's end the arm may take to settle (longer
  // for a whole-body motion, where the base's final correction still sways the arm).
  ArmExecution(planning::Trajectory trajectory, std::vector<std::size_t> joints,
               std::shared_ptr<ArmExecutionListener> listener,
               double settle_timeout = kSettleTimeout);

  ExecutionId id() const { return id_; }

  // Called by the simulation before the arm controller; false once finished (listener told).
  bool update(const mjModel& model, control::ArmController& arm, const mjData& data,
              const model::RobotLayout& layout);
  void cancel() { cancel_requested_ = true; }
  // Ends it at once (e.g. a reset), as failed with `reason`.
  void abort(const std::string& reason);

  const std::vector<std::size_t>& joints() const { return joints_; }

 private:
  enum class Phase { following, braking, stopping, settling, done };
  // Following: brake along the path (braking), else hold where the reference stops (stopping).
  void start_braking(control::ArmController& arm, const model::RobotLayout& layout, double t);
  void brake_along_path(control::ArmController& arm, const mjData& data,
                        const model::RobotLayout& layout, double t);
  void hold(control::ArmController& arm, const model::RobotLayout& layout);
  // s, how long slowing the trajectory's time from `t` to a stop takes within the joints'
  // acceleration limits.
  double braking_time(const model::RobotLayout& layout, double t);
  void follow(control::ArmController& arm, const mjData& data, const model::RobotLayout& layout,
              double t);
  // rad: the largest joint distance from `now` to the trajectory's last point.
  double error_to_goal(const std::vector<double>& now) const;
  void settle(const mjData& data, const model::RobotLayout& layout, double t);
  std::vector<double> actual(const mjData& data, const model::RobotLayout& layout) const;
  void finish(ExecutionStatus status, const std::string& error);

  const ExecutionId id_ = next_execution_id();
  planning::Trajectory trajectory_;
  std::vector<std::size_t> joints_;
  std::shared_ptr<ArmExecutionListener> listener_;
  Phase phase_ = Phase::following;
  bool cancel_requested_ = false;
  double start_time_ = -1.0;
  double settle_start_ = 0.0;
  double brake_start_ = 0.0;                // s, sim time since start when braking began
  double brake_from_ = 0.0;                 // s, the trajectory time it began at
  double brake_time_ = 0.0;                 // s to a stop
  double settled_since_ = -1.0;             // s, since when the arm has been settled
  double settle_timeout_ = kSettleTimeout;  // s
  bool goal_reached_ = false;
  double max_error_ = 0.0;
  double sum_squared_error_ = 0.0;
  std::size_t error_samples_ = 0;
  double goal_error_ = 0.0;
  double now_ = 0.0;
  int steps_ = 0;
  std::vector<double> q_, qd_, qdd_;
  std::vector<std::string> contacts_;
};

}  // namespace porthos::execution
