#pragma once
// Forward kinematics and Jacobians of a RobotModel, in the robot's root (base_link) frame.
// Pure functions of an immutable model and a joint vector: thread-safe.

#include <vector>

#include <Eigen/Core>

#include "porthos/planning/robot_model.hpp"

namespace porthos::planning {

using JointVector = std::vector<double>;  // one value per RobotModel variable

// out = a * b for rigid motions, inline (Eigen's transform product is a call on the hot path);
// out must be neither a nor b.
inline void compose(const Isometry& a, const Isometry& b, Isometry& out) {
  out.translation().noalias() = a.linear() * b.translation() + a.translation();
  out.linear().noalias() = a.linear() * b.linear();
}

// out = the link's pose from its parent's: parent * origin * its joint's motion at q (rotating
// or sliding the frame in place, not a product with the motion's identity parts); out must not
// be parent.
void place_link(const Link& link, const Isometry& parent, const JointVector& q, Isometry& out);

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
