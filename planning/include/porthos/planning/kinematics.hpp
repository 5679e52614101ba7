#pragma once
// Forward kinematics and Jacobians of a RobotModel, in the robot's root (base_link) frame.
// Pure functions of an immutable model and a joint vector: thread-safe.

#include <vector>

#include <Eigen/Core>

#include "porthos/planning/robot_model.hpp"

namespace porthos::planning {

using JointVector = std::vector<double>;  // one value per RobotModel variable

// Moves `pose` by the link's joint at `value` (pose = pose * the joint's motion; nothing for a
// fixed joint), without a whole product with the motion's identity parts.
void apply_joint(const Link& link, double value, Isometry& pose);

// Pose of every link in the root frame.
std::vector<Isometry> forward_kinematics(const RobotModel& model, const JointVector& q);

// Pose of one link in the root frame.
Isometry link_pose(const RobotModel& model, const JointVector& q, int link);

// 6 x |variables| geometric Jacobian of `link`'s origin (rows: linear velocity, angular
// velocity, root frame) restricted to the columns of `variables`.
Eigen::MatrixXd jacobian(const RobotModel& model, const JointVector& q, int link,
                         const std::vector<int>& variables);

// Orientation error as a rotation vector taking `actual` to `target` (rad).
Eigen::Vector3d rotation_error(const Eigen::Matrix3d& actual, const Eigen::Matrix3d& target);

}  // namespace porthos::planning
