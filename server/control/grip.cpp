#include "control/grip.hpp"

#include <algorithm>

namespace porthos::control {

namespace {

// The joint each finger pad belongs to and the sign of a closing effort on it (claw_right opens
// positive, claw_left negative).
std::size_t finger_joint(const model::RobotLayout& layout, std::size_t f) {
  return f == 0 ? layout.claw_right_index() : layout.claw_left_index();
}
constexpr std::array<double, 2> kClosingSign{-1.0, 1.0};

}  // namespace

FingerContacts finger_contacts(const mjModel& model, const mjData& data,
                               const model::RobotLayout& layout) {
  FingerContacts out;
  const int robot_root = model.body_rootid[layout.base_body()];
  for (int i = 0; i < data.ncon; ++i) {
    const mjContact& contact = data.contact[i];
    for (std::size_t f = 0; f < 2; ++f) {
      const int pad = layout.finger_geoms()[f];
      if (contact.geom1 != pad && contact.geom2 != pad) continue;
      const int other = model.geom_bodyid[contact.geom1 == pad ? contact.geom2 : contact.geom1];
      if (other != 0 && model.body_rootid[other] == robot_root) continue;  // the robot itself
      if (out[f].body >= 0 && out[f].body != other) continue;  // the first body touched counts
      if (out[f].body < 0) out[f].geom = contact.geom1 == pad ? contact.geom2 : contact.geom1;
      out[f].body = other;
      if (contact.efc_address >= 0) {
        mjtNum force[6];
        mj_contactForce(&model, &data, i, force);
        out[f].normal_force += force[0];
      }
    }
  }
  return out;
}

void Grip::command(double target_opening, double present_opening, double force) {
  closing_ = target_opening < present_opening;
  force_ = force;
  pressed_ = {-1, -1};
  steps_without_contact_ = {0, 0};
}

void Grip::reset(ArmController& arm, const model::RobotLayout& layout) {
  closing_ = false;
  pressed_ = {-1, -1};
  for (std::size_t f = 0; f < 2; ++f) arm.set_effort_override(finger_joint(layout, f), {});
}

void Grip::carry_over(const Grip& previous) {
  closing_ = previous.closing_;
  force_ = previous.force_;
}

void Grip::update(const FingerContacts& contacts, const mjData& data, ArmController& arm,
                  const model::RobotLayout& layout) {
  for (std::size_t f = 0; f < 2; ++f) {
    if (closing_ && contacts[f].body >= 0) {
      steps_without_contact_[f] = 0;
      pressed_[f] = contacts[f].body;
    } else if (!closing_ || (pressed_[f] >= 0 && ++steps_without_contact_[f] >= kReleaseSteps)) {
      pressed_[f] = -1;
    }
  }
  // Both joints slide along link7's x: the fingers are symmetric when their positions cancel.
  double centring = 0.0;
  if (pressed_[0] >= 0 && pressed_[1] >= 0) {
    const auto& right = layout.joints()[layout.claw_right_index()];
    const auto& left = layout.joints()[layout.claw_left_index()];
    const double asymmetry = data.qpos[right.qpos_adr] + data.qpos[left.qpos_adr];
    const double rate = data.qvel[right.dof_adr] + data.qvel[left.dof_adr];
    centring = -(kCentringStiffness * asymmetry + kCentringDamping * rate);
  }
  for (std::size_t f = 0; f < 2; ++f) {
    // A finger not pressing (not closing, or touching nothing) follows its position setpoint.
    arm.set_effort_override(
        finger_joint(layout, f),
        pressed_[f] >= 0 ? std::optional(kClosingSign[f] * force_ + centring) : std::nullopt);
  }
}

int Grip::grasped_body(const mjModel& model) const {
  const int body = pressed_[0];
  if (body <= 0 || body != pressed_[1] || model.body_jntnum[body] == 0) return -1;
  return model.jnt_type[model.body_jntadr[body]] == mjJNT_FREE ? body : -1;
}

}  // namespace porthos::control
