#pragma once
// Following a joint trajectory with the arm, inside the simulation thread: each step sets the
// arm PIDs' references (position, velocity, acceleration: the feedforward uses them) from the
// trajectory at the current simulated time; after its end the arm holds the last point until it
// settles. Cancelling decelerates every joint to a stop within its acceleration limit.
//
// Thread ownership: created anywhere, then owned and updated by the simulation thread only. It
// reports through an ExecutionListener, called on the simulation thread.

#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "control/arm_controller.hpp"
#include "porthos/planning/trajectory.hpp"
#include "sim/robot_layout.hpp"

namespace porthos::motion {

struct ExecutionOutcome {
  enum class Status { succeeded, canceled, failed };
  Status status = Status::succeeded;
  std::string error;
  double duration = 0.0;            // s of simulated time, start to settled
  double trajectory_duration = 0.0; // s
  double goal_error = 0.0;          // rad, largest joint error at the end
  double max_tracking_error = 0.0;  // rad, largest joint error while following
  double rms_tracking_error = 0.0;  // rad
  // What the moving arm touched outside the robot (MuJoCo contacts), as "arm body/other body".
  std::vector<std::string> contacts;
};

class ExecutionListener {
 public:
  virtual ~ExecutionListener() = default;
  virtual void started(double sim_time) = 0;
  virtual void progress(double fraction, double tracking_error) = 0;
  virtual void sample(double t, const std::vector<double>& desired,
                      const std::vector<double>& actual) = 0;
  virtual void finished(const ExecutionOutcome& outcome) = 0;
};

class ArmExecution {
 public:
  static constexpr double kGoalTolerance = 0.1;   // rad (the thesis's controllers)
  static constexpr double kSettleTolerance = 0.01;  // rad
  static constexpr double kSettleTimeout = 2.0;   // s

  // `joints`: RobotLayout joint indices, one per trajectory column.
  ArmExecution(planning::Trajectory trajectory, std::vector<std::size_t> joints,
               std::shared_ptr<ExecutionListener> listener);

  // Called by the simulation before the arm controller; false once finished (listener told).
  bool update(const mjModel& model, control::ArmController& arm, const mjData& data,
              const sim::RobotLayout& layout);
  void cancel() { cancel_requested_ = true; }
  // Ends it at once (e.g. a reset), as failed with `reason`.
  void abort(const std::string& reason);

  const std::vector<std::size_t>& joints() const { return joints_; }

 private:
  enum class Phase { following, settling, stopping, done };
  void finish(ExecutionOutcome::Status status, const std::string& error);
  void record_contacts(const mjModel& model, const mjData& data, const sim::RobotLayout& layout);

  planning::Trajectory trajectory_;
  std::vector<std::size_t> joints_;
  std::shared_ptr<ExecutionListener> listener_;
  Phase phase_ = Phase::following;
  bool cancel_requested_ = false;
  double start_time_ = -1.0;
  double settle_start_ = 0.0;
  double max_error_ = 0.0;
  double sum_squared_error_ = 0.0;
  std::size_t error_samples_ = 0;
  double goal_error_ = 0.0;
  double now_ = 0.0;
  int steps_ = 0;
  std::vector<double> q_, qd_, qdd_;
  std::vector<std::string> contacts_;
};

}  // namespace porthos::motion
