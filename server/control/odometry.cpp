#include "control/odometry.hpp"

namespace porthos::control {

planning::WheelSpeeds WheelOdometry::wheel_angles(const mjData& data) const {
  planning::WheelSpeeds sum;
  for (const auto& wheel : layout_.wheels()) {
    (wheel.left ? sum.left : sum.right) += data.qpos[wheel.qpos_adr] / 2.0;
  }
  return sum;
}

void WheelOdometry::reset(const mjData& data, const planning::Pose2D& start) {
  pose_ = start;
  last_angles_ = wheel_angles(data);
}

void WheelOdometry::update(const mjData& data, double dt) {
  const auto angles = wheel_angles(data);
  // Angle increments over dt, read as wheel speeds for the kinematics.
  const planning::WheelSpeeds speeds{(angles.left - last_angles_.left) / dt,
                                     (angles.right - last_angles_.right) / dt};
  last_angles_ = angles;
  planning::Twist2D twist = planning::twist_from_wheels(layout_.drive(), speeds);
  if (heading_source_ == HeadingSource::gyro) twist.omega = data.sensordata[layout_.gyro_adr() + 2];
  pose_ = planning::integrate_twist(pose_, twist, dt);
}

}  // namespace porthos::control
