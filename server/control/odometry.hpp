#pragma once
// Dead-reckoning of the base from its wheel encoders with the thesis kinematics. The heading comes
// from the yaw-rate gyro by default (the P3-AT's gyro-corrected odometry), because skid steering
// makes the wheels overstate rotation; `wheels` uses the encoders alone.

#include <string_view>

#include <mujoco/mujoco.h>

#include "model/robot_layout.hpp"
#include "porthos/common/names.hpp"
#include "porthos/planning/diff_drive.hpp"

namespace porthos::control {

using porthos::HeadingSource;

class WheelOdometry {
 public:
  explicit WheelOdometry(const model::RobotLayout& layout) : layout_(layout) {}

  void reset(const mjData& data, const planning::Pose2D& start);
  // Call once per step, after the step (uses the wheel angles and the gyro reading).
  void update(const mjData& data, double dt);

  const planning::Pose2D& pose() const { return pose_; }
  HeadingSource heading_source() const { return heading_source_; }
  void set_heading_source(HeadingSource source) { heading_source_ = source; }

 private:
  planning::WheelSpeeds wheel_angles(const mjData& data) const;

  const model::RobotLayout& layout_;
  planning::Pose2D pose_;
  planning::WheelSpeeds last_angles_;  // mean wheel angle per side (rad)
  HeadingSource heading_source_ = HeadingSource::gyro;
};

}  // namespace porthos::control
