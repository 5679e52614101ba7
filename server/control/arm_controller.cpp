#include "control/arm_controller.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <string>

namespace porthos::control {

PidGains thesis_gains(std::string_view joint) {
  static const std::map<std::string, PidGains, std::less<>> table = {
      {"shoulder_base", {1.0, 0.6, 0.3, std::numeric_limits<double>::infinity()}},
      {"shoulder_pitch", {4.0, 2.5, 1.8, 10.0}},
      {"shoulder_yaw", {4.0, 3.0, 0.05, 10.0}},
      {"elbow_pitch", {3.0, 2.0, 0.5, 10.0}},
      {"wrist_roll", {4.0, 2.0, 0.0, 10.0}},
      {"wrist_yaw", {4.0, 1.0, 0.0, 10.0}},
      {"wrist_pitch", {3.0, 1.0, 0.0, 10.0}},
      {"claw_left", {4.0, 3.0, 2.0, 1.0}},
      {"claw_right", {4.0, 3.0, 2.0, 1.0}},
  };
  const auto it = table.find(joint);
  return it == table.end() ? PidGains{} : it->second;
}

ArmController::ArmController(const model::RobotLayout& layout, ArmMode mode)
    : layout_(layout), mode_(mode) {
  for (const auto& info : layout_.joints()) {
    Joint joint;
    joint.info = &info;
    joints_.push_back(joint);
  }
  configure_pids();
}

void ArmController::configure_pids() {
  for (auto& joint : joints_) {
    PidGains gains = thesis_gains(joint.info->name);
    if (mode_ == ArmMode::feedforward) {
      // A joint without a thesis clamp still must not wind up past what its motor can give.
      gains.i_clamp = std::min(gains.i_clamp, joint.info->effort);
      joint.pid = Pid(gains, joint.info->effort, Pid::AntiWindup::clamp_conditional);
    } else {
      joint.pid = Pid(gains, joint.info->effort, Pid::AntiWindup::clamp);
    }
  }
}

void ArmController::set_mode(ArmMode mode) {
  mode_ = mode;
  configure_pids();
}

void ArmController::reset(const mjData& data) {
  for (auto& joint : joints_) {
    joint.setpoint.reset(data.qpos[joint.info->qpos_adr]);
    joint.pid.reset();
    joint.effort = 0.0;
    joint.effort_override.reset();
    joint.resume = false;
  }
}

void ArmController::set_goal(std::size_t joint, double goal, double velocity_scale) {
  const auto& info = *joints_[joint].info;
  joints_[joint].setpoint.set_goal(std::clamp(goal, info.lower, info.upper),
                                   info.velocity * velocity_scale, info.acceleration);
}

void ArmController::set_reference(std::size_t joint, const JointReference& reference) {
  joints_[joint].setpoint.set_reference(reference);
}

void ArmController::set_effort_override(std::size_t joint, std::optional<double> effort) {
  auto& j = joints_[joint];
  if (effort) effort = std::clamp(*effort, -j.info->effort, j.info->effort);
  if (!effort && j.effort_override) j.resume = true;
  j.effort_override = effort;
}

void ArmController::update(const mjModel& model, mjData& data) {
  const double dt = model.opt.timestep;
  for (auto& joint : joints_) joint.setpoint.advance(dt);

  if (mode_ == ArmMode::feedforward) {
    reference_acceleration_.assign(model.nv, 0.0);
    inertial_torque_.resize(model.nv);
    for (const auto& joint : joints_) {
      reference_acceleration_[joint.info->dof_adr] = joint.setpoint.reference().acceleration;
    }
    mj_mulM(&model, &data, inertial_torque_.data(), reference_acceleration_.data());
    payload_torque_.assign(model.nv, 0.0);
    if (payload_ > 0) {
      // Joint torques that carry the payload's weight and accelerate its mass with the
      // reference (a point mass at its centre, carried by link7): J^T m (J qdd_ref - g).
      jacobian_.resize(3 * model.nv);
      mj_jac(&model, &data, jacobian_.data(), nullptr, data.xipos + 3 * payload_,
             layout_.end_effector_body());
      const double mass = model.body_mass[payload_];
      double force[3];
      for (int k = 0; k < 3; ++k) {
        double acceleration = -model.opt.gravity[k];
        for (int dof = 0; dof < model.nv; ++dof) {
          acceleration += jacobian_[k * model.nv + dof] * reference_acceleration_[dof];
        }
        force[k] = mass * acceleration;
      }
      for (int dof = 0; dof < model.nv; ++dof) {
        for (int k = 0; k < 3; ++k)
          payload_torque_[dof] += jacobian_[k * model.nv + dof] * force[k];
      }
    }
  }

  for (auto& joint : joints_) {
    const auto& info = *joint.info;
    if (joint.effort_override) {
      joint.pid.reset();
      joint.effort = *joint.effort_override;
      data.ctrl[info.actuator_id] = joint.effort;
      continue;
    }
    if (joint.resume) {
      const double goal = joint.setpoint.goal();
      joint.setpoint.reset(data.qpos[info.qpos_adr]);
      joint.setpoint.set_goal(goal, info.velocity, info.acceleration);
      joint.resume = false;
    }
    const JointReference& ref = joint.setpoint.reference();
    double feedforward = 0.0;
    if (mode_ == ArmMode::feedforward) {
      feedforward = inertial_torque_[info.dof_adr] + data.qfrc_bias[info.dof_adr] +
                    payload_torque_[info.dof_adr] + info.damping * ref.velocity;
    }
    const double error = ref.position - data.qpos[info.qpos_adr];
    const double error_rate = ref.velocity - data.qvel[info.dof_adr];
    joint.effort = joint.pid.update(error, error_rate, dt, feedforward);
    data.ctrl[info.actuator_id] = joint.effort;
  }
}

}  // namespace porthos::control
