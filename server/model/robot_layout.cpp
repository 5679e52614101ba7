#include "model/robot_layout.hpp"

#include <stdexcept>
#include <string>

#include "porthos/planning/robot_model_mujoco.hpp"

namespace porthos::model {

namespace {

constexpr std::array<std::string_view, 9> kControlledJoints = {
    "shoulder_base", "shoulder_pitch", "shoulder_yaw", "elbow_pitch", "wrist_roll",
    "wrist_yaw",     "wrist_pitch",    "claw_right",   "claw_left"};

constexpr std::array<std::string_view, 4> kWheels = {"front_left_wheel", "rear_left_wheel",
                                                     "front_right_wheel", "rear_right_wheel"};

int require_id(const mjModel& model, mjtObj type, std::string_view name, const char* what) {
  const int id = mj_name2id(&model, type, std::string(name).c_str());
  if (id < 0) {
    throw std::runtime_error("model has no " + std::string(what) + " '" + std::string(name) +
                             "' (is the Porthos robot included?)");
  }
  return id;
}

int actuator_for_joint(const mjModel& model, int joint_id, std::string_view name) {
  for (int a = 0; a < model.nu; ++a) {
    if (model.actuator_trntype[a] == mjTRN_JOINT && model.actuator_trnid[2 * a] == joint_id)
      return a;
  }
  throw std::runtime_error("joint '" + std::string(name) + "' has no actuator");
}

}  // namespace

RobotLayout RobotLayout::from_model(const mjModel& model) {
  RobotLayout layout;
  for (std::string_view name : kControlledJoints) {
    ControlledJoint joint;
    joint.name = std::string(name);
    joint.group = name.starts_with("claw") ? JointGroup::gripper : JointGroup::arm;
    joint.joint_id = require_id(model, mjOBJ_JOINT, name, "joint");
    joint.prismatic = model.jnt_type[joint.joint_id] == mjJNT_SLIDE;
    joint.qpos_adr = model.jnt_qposadr[joint.joint_id];
    joint.dof_adr = model.jnt_dofadr[joint.joint_id];
    joint.actuator_id = actuator_for_joint(model, joint.joint_id, name);
    joint.lower = model.jnt_range[2 * joint.joint_id];
    joint.upper = model.jnt_range[2 * joint.joint_id + 1];
    joint.effort = model.actuator_ctrlrange[2 * joint.actuator_id + 1];
    joint.velocity = planning::mujoco_numeric(model, "velocity_limit/" + joint.name, 1.0);
    joint.acceleration = planning::mujoco_numeric(model, "acceleration_limit/" + joint.name,
                                                  planning::default_acceleration_limit(name));
    joint.damping = model.dof_damping[joint.dof_adr];
    layout.joints_.push_back(std::move(joint));
  }
  for (std::size_t i = 0; i < kWheels.size(); ++i) {
    Wheel& wheel = layout.wheels_[i];
    wheel.name = std::string(kWheels[i]);
    wheel.left = kWheels[i].find("left") != std::string_view::npos;
    const int joint_id = require_id(model, mjOBJ_JOINT, kWheels[i], "wheel joint");
    wheel.dof_adr = model.jnt_dofadr[joint_id];
    wheel.qpos_adr = model.jnt_qposadr[joint_id];
    wheel.actuator_id = actuator_for_joint(model, joint_id, kWheels[i]);
    wheel.torque_limit = model.actuator_ctrlrange[2 * wheel.actuator_id + 1];
  }
  layout.drive_.wheel_radius = planning::mujoco_numeric(model, "drive/wheel_radius", 0.111);
  layout.drive_.wheel_separation = planning::mujoco_numeric(model, "drive/wheel_separation", 0.40);
  layout.drive_limits_.max_v = planning::mujoco_numeric(model, "drive/max_linear_velocity", 1.0);
  layout.drive_limits_.max_omega =
      planning::mujoco_numeric(model, "drive/max_angular_velocity", 2.0);
  layout.drive_limits_.max_accel =
      planning::mujoco_numeric(model, "drive/max_linear_acceleration", 1.0);
  layout.drive_limits_.max_alpha =
      planning::mujoco_numeric(model, "drive/max_angular_acceleration", 3.0);
  layout.drive_limits_.turn_slip_factor =
      planning::mujoco_numeric(model, "drive/turn_slip_factor", 1.0);

  layout.base_body_ = require_id(model, mjOBJ_BODY, "base_link", "body");
  const int base_joint = require_id(model, mjOBJ_JOINT, "base", "free joint");
  if (model.jnt_type[base_joint] != mjJNT_FREE)
    throw std::runtime_error("joint 'base' must be free");
  layout.base_qpos_adr_ = model.jnt_qposadr[base_joint];
  layout.base_dof_adr_ = model.jnt_dofadr[base_joint];
  layout.end_effector_body_ = require_id(model, mjOBJ_BODY, "link7", "body");
  const int gyro = require_id(model, mjOBJ_SENSOR, "base_gyro", "sensor");
  layout.gyro_adr_ = model.sensor_adr[gyro];
  layout.kinect_camera_ = require_id(model, mjOBJ_CAMERA, "kinect", "camera");
  layout.finger_geoms_ = {require_id(model, mjOBJ_GEOM, "claw1", "geom"),
                          require_id(model, mjOBJ_GEOM, "claw2", "geom")};
  layout.tcp_site_ = require_id(model, mjOBJ_SITE, "gripper_tcp", "site");
  for (int b = 0; b < model.nbody; ++b) {
    if (model.body_rootid[b] == model.body_rootid[layout.base_body_]) layout.bodies_.push_back(b);
  }
  return layout;
}

const ControlledJoint* RobotLayout::find_joint(std::string_view name) const {
  const auto index = joint_index(name);
  return index ? &joints_[*index] : nullptr;
}

std::optional<std::size_t> RobotLayout::joint_index(std::string_view name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return i;
  }
  return std::nullopt;
}

double RobotLayout::max_gripper_opening() const {
  return joints_[claw_right_index()].upper - joints_[claw_left_index()].lower;
}

}  // namespace porthos::model
