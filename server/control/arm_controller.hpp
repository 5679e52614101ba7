#pragma once
// One PID per position-controlled joint (7 arm joints, 2 claws) with the thesis gains, running
// every simulation step, output saturated at the joint's torque limit. In the default
// `feedforward` mode each PID adds MuJoCo's inverse dynamics of its reference (mass matrix times
// reference acceleration, gravity and Coriolis bias, joint damping) so the PIDs only correct
// residuals; `thesis` mode is the thesis's controller alone.

#include <optional>
#include <string_view>
#include <vector>

#include <mujoco/mujoco.h>

#include "control/joint_setpoint.hpp"
#include "control/pid.hpp"
#include "model/robot_layout.hpp"
#include "porthos/common/names.hpp"

namespace porthos::control {

using porthos::ArmMode;

// Thesis table 3.2 (ROBOT.md 2.7), by joint name.
PidGains thesis_gains(std::string_view joint);

class ArmController {
 public:
  explicit ArmController(const model::RobotLayout& layout, ArmMode mode = ArmMode::feedforward);

  ArmMode mode() const { return mode_; }
  // Switching modes resets the integrators (their meaning changes with the feedforward).
  void set_mode(ArmMode mode);

  // Setpoints at the current positions, integrators cleared.
  void reset(const mjData& data);
  void set_goal(std::size_t joint, double goal, double velocity_scale = 1.0);
  void set_reference(std::size_t joint, const JointReference& reference);
  // A fixed effort (N*m or N, within the joint's limit) instead of the PID, e.g. a finger pressing
  // an object (control/grip.hpp); nullopt gives the joint back to its PID, its setpoint restarted
  // from where the joint is (at full speed towards the same goal), so it resumes without a jump.
  void set_effort_override(std::size_t joint, std::optional<double> effort);

  // A body the gripper holds (not part of the robot's model): in feedforward mode its weight and
  // the force that accelerates it with link7 are added to the feedforward, as the arm's own
  // links' are (a point mass at its centre: its rotational inertia is left out). -1: none.
  void set_payload(int body) { payload_ = body; }

  // Call after mj_step1 (needs qM and qfrc_bias of the current state); writes data.ctrl.
  void update(const mjModel& model, mjData& data);

  std::size_t size() const { return joints_.size(); }
  double goal(std::size_t joint) const { return joints_[joint].setpoint.goal(); }
  const JointReference& reference(std::size_t joint) const {
    return joints_[joint].setpoint.reference();
  }
  double effort(std::size_t joint) const { return joints_[joint].effort; }
  bool at_goal(std::size_t joint) const { return joints_[joint].setpoint.at_goal(); }

 private:
  struct Joint {
    const model::ControlledJoint* info = nullptr;
    JointSetpoint setpoint;
    Pid pid;
    double effort = 0.0;
    std::optional<double> effort_override;
    bool resume = false;  // the override ended: restart the setpoint from where the joint is
  };
  void configure_pids();

  const model::RobotLayout& layout_;
  ArmMode mode_;
  std::vector<Joint> joints_;
  std::vector<mjtNum> reference_acceleration_;  // nv, scratch for the feedforward
  std::vector<mjtNum> inertial_torque_;         // nv, scratch
  std::vector<mjtNum> payload_torque_;          // nv, scratch
  std::vector<mjtNum> jacobian_;                // 3 x nv, scratch
  int payload_ = -1;
};

}  // namespace porthos::control
