#include "porthos/planning/kinematics.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace porthos::planning {

namespace {

// The index of the coordinate axis that `axis` lies along (+1 or -1 there, 0 elsewhere), or -1.
int coordinate_axis(const Eigen::Vector3d& axis) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(axis[k]) == 1.0 && axis[(k + 1) % 3] == 0.0 && axis[(k + 2) % 3] == 0.0) return k;
  }
  return -1;
}

// pose's frame = its frame * rotation by `angle` about `axis`. About a coordinate axis (every
// arm joint in the MJCF) only two columns mix: a quarter of the general product's work, and no
// rotation matrix to build.
void rotate_frame(Isometry& pose, const Eigen::Vector3d& axis, double angle) {
  const int k = coordinate_axis(axis);
  if (k < 0) {
    pose.linear() = pose.linear() * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    return;
  }
  const double s = std::sin(angle) * axis[k];
  const double c = std::cos(angle);
  auto frame = pose.linear();
  const Eigen::Vector3d col_i = frame.col((k + 1) % 3);
  auto col_j = frame.col((k + 2) % 3);
  frame.col((k + 1) % 3) = c * col_i + s * col_j;
  col_j = c * col_j - s * col_i;
}

}  // namespace

void place_link(const Link& link, const Isometry& parent, const JointVector& q, Isometry& out) {
  compose(parent, link.origin, out);
  if (link.variable < 0) return;
  const double value = q[link.variable];
  switch (link.joint_type) {
    case JointType::revolute:
    case JointType::continuous:
      rotate_frame(out, link.axis, value);
      break;
    case JointType::prismatic:
      out.translation() += out.linear() * (link.axis * value);
      break;
    case JointType::fixed:
      break;
  }
}

std::vector<Isometry> forward_kinematics(const RobotModel& model, const JointVector& q) {
  const auto& links = model.links();
  std::vector<Isometry> poses(links.size());
  for (std::size_t i = 0; i < links.size(); ++i) {
    const auto& link = links[i];
    const Isometry parent = link.parent >= 0 ? poses[link.parent] : Isometry::Identity();
    place_link(link, parent, q, poses[i]);
  }
  return poses;
}

Isometry link_pose(const RobotModel& model, const JointVector& q, int link) {
  // Walk from the link up to the root, then compose downwards.
  std::vector<int> chain;
  for (int i = link; i >= 0; i = model.links()[i].parent) chain.push_back(i);
  Isometry pose = Isometry::Identity();
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    Isometry child;
    place_link(model.links()[*it], pose, q, child);
    pose = child;
  }
  return pose;
}

Eigen::MatrixXd jacobian(const RobotModel& model, const JointVector& q, int link,
                         const std::vector<int>& variables) {
  const auto poses = forward_kinematics(model, q);
  const Eigen::Vector3d point = poses[link].translation();
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(6, static_cast<Eigen::Index>(variables.size()));
  // A variable moves `link` only when its link is on the chain from the root.
  for (int i = link; i >= 0; i = model.links()[i].parent) {
    const auto& l = model.links()[i];
    if (l.variable < 0) continue;
    const auto column = std::find(variables.begin(), variables.end(), l.variable);
    if (column == variables.end()) continue;
    const Eigen::Index c = column - variables.begin();
    const Eigen::Vector3d axis = poses[i].linear() * l.axis;
    if (l.joint_type == JointType::prismatic) {
      j.block<3, 1>(0, c) = axis;
    } else {
      j.block<3, 1>(0, c) = axis.cross(point - poses[i].translation());
      j.block<3, 1>(3, c) = axis;
    }
  }
  return j;
}

Eigen::Vector3d rotation_error(const Eigen::Matrix3d& actual, const Eigen::Matrix3d& target) {
  const Eigen::AngleAxisd delta(target * actual.transpose());
  return delta.angle() * delta.axis();
}

}  // namespace porthos::planning
