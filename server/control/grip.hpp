#pragma once
// The gripper's grip. Closing moves each finger on its position setpoint until its pad touches
// something outside the robot; from then on that finger presses with the grip force (a
// force-limited servo, as the Cyton's gripper is) until the gripper is told to open, or the pad
// has lost its contact for kReleaseSteps steps (then it closes on its setpoint again). While both
// press, a centring term keeps the fingers symmetric about the tool centre point, as the Cyton's
// single-servo linkage does (two free force-controlled fingers would let what they hold drift
// along the closing axis). Whatever the fingers hold is held by the pads' contacts and friction
// alone: no weld.

#include <array>
#include <string>

#include <mujoco/mujoco.h>

#include "control/arm_controller.hpp"
#include "model/robot_layout.hpp"

namespace porthos::control {

// What one finger pad touches outside the robot.
struct FingerContact {
  int body = -1;              // the body touched, -1 for nothing (0: a geom of the world body)
  int geom = -1;              // the first of its geoms touched
  double normal_force = 0.0;  // N, summed over the pad's contacts with that body
};
using FingerContacts = std::array<FingerContact, 2>;  // claw_right's pad, claw_left's pad

// The pads' contacts with bodies outside the robot (the floor plane too). Normal forces are the
// constraint solver's, valid after mj_step2 or mj_forward; after mj_step1 only `body` is.
FingerContacts finger_contacts(const mjModel& model, const mjData& data,
                               const model::RobotLayout& layout);

class Grip {
 public:
  static constexpr double kDefaultForce = 3.0;  // N per finger
  static constexpr int kReleaseSteps = 10;      // 20 ms at the 2 ms step
  // Soft: a stiffer centring (200 N/m) shook the arm while it carried the can (60 mrad of
  // tracking error in shoulder_base, against 8 mrad here and 4 mrad with none).
  static constexpr double kCentringStiffness = 20.0;  // N/m of asymmetry
  static constexpr double kCentringDamping = 0.5;     // N*s/m

  // A new gripper command: it closes when `target_opening` is narrower than `present_opening`,
  // pressing with `force` (N per finger) once in contact. Any command first lets go.
  void command(double target_opening, double present_opening, double force);
  // Every step between mj_step1 and ArmController::update.
  void update(const FingerContacts& contacts, const mjData& data, ArmController& arm,
              const model::RobotLayout& layout);
  void reset(ArmController& arm, const model::RobotLayout& layout);
  // Keeps `previous`'s command in a rebuilt model (its body ids may differ: contacts re-engage).
  void carry_over(const Grip& previous);

  bool closing() const { return closing_; }
  double force() const { return force_; }
  // The body finger `f` (0 right, 1 left) presses, or -1.
  int pressed_body(std::size_t f) const { return pressed_[f]; }
  // Both fingers press the same body, and it is free to move (a table is pressed, not held).
  int grasped_body(const mjModel& model) const;

 private:
  bool closing_ = false;
  double force_ = kDefaultForce;
  std::array<int, 2> pressed_{-1, -1};
  std::array<int, 2> steps_without_contact_{0, 0};
};

}  // namespace porthos::control
