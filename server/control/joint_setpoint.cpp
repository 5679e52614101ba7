#include "control/joint_setpoint.hpp"

#include <algorithm>
#include <cmath>

namespace porthos::control {

void JointSetpoint::reset(double position) {
  reference_ = {position, 0.0, 0.0};
  goal_ = position;
  external_ = false;
}

void JointSetpoint::set_goal(double goal, double max_velocity, double max_acceleration) {
  goal_ = goal;
  max_velocity_ = max_velocity;
  max_acceleration_ = max_acceleration;
  external_ = false;
}

void JointSetpoint::set_reference(const JointReference& reference) {
  reference_ = reference;
  goal_ = reference.position;
  external_ = true;
}

const JointReference& JointSetpoint::advance(double dt) {
  if (external_) return reference_;
  const double error = goal_ - reference_.position;
  const double v = reference_.velocity;
  const double dv_max = max_acceleration_ * dt;
  if (std::abs(error) < 1e-12 && std::abs(v) <= dv_max) {
    reference_ = {goal_, 0.0, -v / dt};
    return reference_;
  }
  // Discrete braking: with q += v dt and |dv| <= a dt per step, from speed (m + f) a dt the joint
  // covers a dt^2 (m (m + 1) / 2 + f (m + 1)); invert it for the fastest speed that still stops on
  // the goal, so the profile lands exactly without overshoot or a final velocity jump.
  const double steps_of_travel = std::abs(error) / (dv_max * dt);
  const double m = std::floor((std::sqrt(1.0 + 8.0 * steps_of_travel) - 1.0) / 2.0);
  const double stopping_speed = dv_max * (m + (steps_of_travel - m * (m + 1.0) / 2.0) / (m + 1.0));
  const double wanted = std::copysign(std::min(max_velocity_, stopping_speed), error);
  const double new_v = v + std::clamp(wanted - v, -dv_max, dv_max);
  reference_ = {reference_.position + new_v * dt, new_v, (new_v - v) / dt};
  return reference_;
}

}  // namespace porthos::control
