#pragma once
// Where the Porthos robot lives inside a compiled model: joint, actuator and sensor indices and the
// limits the controllers need. Built once per model; immutable and shared with the model.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <mujoco/mujoco.h>

#include "porthos/planning/diff_drive.hpp"

namespace porthos::model {

enum class JointGroup { arm, gripper };

// A position-controlled joint (arm or gripper) and its limits.
struct ControlledJoint {
  std::string name;
  JointGroup group = JointGroup::arm;
  bool prismatic = false;
  int joint_id = -1;
  int qpos_adr = -1;
  int dof_adr = -1;
  int actuator_id = -1;
  double lower = 0.0;  // rad or m
  double upper = 0.0;
  double effort = 0.0;        // N*m or N (actuator control range)
  double velocity = 0.0;      // rad/s or m/s
  double acceleration = 0.0;  // rad/s^2 or m/s^2 (setpoint generation)
  double damping = 0.0;       // the model's joint damping, compensated by feedforward
};

struct Wheel {
  std::string name;
  bool left = false;
  int dof_adr = -1;
  int qpos_adr = -1;
  int actuator_id = -1;
  double torque_limit = 0.0;
};

struct DriveLimits {
  double max_v = 1.0;      // m/s
  double max_omega = 2.0;  // rad/s
  double max_accel = 1.0;  // m/s^2
  double max_alpha = 3.0;  // rad/s^2
  // How much faster the wheels must turn than the unicycle model says for a given yaw rate
  // (skid steering); the starting point of the base controller's slip compensation.
  double turn_slip_factor = 1.0;
};

class RobotLayout {
 public:
  // Throws std::runtime_error naming what is missing when the model does not hold Porthos.
  static RobotLayout from_model(const mjModel& model);

  // Arm joints first (shoulder_base .. wrist_pitch), then claw_right, claw_left.
  const std::vector<ControlledJoint>& joints() const { return joints_; }
  const ControlledJoint* find_joint(std::string_view name) const;
  std::optional<std::size_t> joint_index(std::string_view name) const;
  static constexpr std::size_t arm_joint_count = 7;
  std::size_t claw_right_index() const { return arm_joint_count; }
  std::size_t claw_left_index() const { return arm_joint_count + 1; }

  const std::array<Wheel, 4>& wheels() const { return wheels_; }
  const planning::DriveGeometry& drive() const { return drive_; }
  const DriveLimits& drive_limits() const { return drive_limits_; }

  int base_body() const { return base_body_; }
  int base_qpos_adr() const { return base_qpos_adr_; }
  int base_dof_adr() const { return base_dof_adr_; }
  int end_effector_body() const { return end_effector_body_; }
  int gyro_adr() const { return gyro_adr_; }
  int kinect_camera() const { return kinect_camera_; }
  // The finger pads' geoms, claw_right's (claw1) then claw_left's (claw2), and the tool centre
  // point between them (site gripper_tcp).
  const std::array<int, 2>& finger_geoms() const { return finger_geoms_; }
  int tcp_site() const { return tcp_site_; }
  // The robot's bodies (base_link and its subtree), by id.
  const std::vector<int>& bodies() const { return bodies_; }
  double max_gripper_opening() const;

 private:
  std::vector<ControlledJoint> joints_;
  std::array<Wheel, 4> wheels_;
  planning::DriveGeometry drive_;
  DriveLimits drive_limits_;
  int base_body_ = -1;
  int base_qpos_adr_ = -1;
  int base_dof_adr_ = -1;
  int end_effector_body_ = -1;
  int gyro_adr_ = -1;
  int kinect_camera_ = -1;
  std::array<int, 2> finger_geoms_{-1, -1};
  int tcp_site_ = -1;
  std::vector<int> bodies_;
};

}  // namespace porthos::model
