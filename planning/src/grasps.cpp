#include "porthos/planning/grasps.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace porthos::planning {

namespace {

constexpr double kUprightTolerance = 0.1;  // rad: a shape's axis this close to vertical is upright

bool upright(const Isometry& shape_in_world) {
  const Eigen::Vector3d axis = shape_in_world.linear().col(2);
  return std::acos(std::clamp(std::abs(axis.z()), 0.0, 1.0)) < kUprightTolerance;
}

std::string millimetres(double metres) {
  std::ostringstream out;
  out << std::lround(metres * 1000.0) << " mm";
  return out.str();
}

}  // namespace

Isometry horizontal_grasp(const Eigen::Vector3d& tcp_world, const Eigen::Vector3d& approach,
                          const GripperGeometry& gripper) {
  const Eigen::Vector3d y = Eigen::Vector3d(approach.x(), approach.y(), 0.0).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(y);  // closing axis, horizontal
  const Eigen::Vector3d z = x.cross(y);                         // down
  Isometry pose = Isometry::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = tcp_world - pose.linear() * gripper.tcp;
  return pose;
}

Isometry top_grasp(const Eigen::Vector3d& tcp_world, double angle, const GripperGeometry& gripper) {
  Isometry pose = Isometry::Identity();
  pose.linear().col(0) = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);  // closing
  pose.linear().col(1) = -Eigen::Vector3d::UnitZ();                               // fingers down
  pose.linear().col(2) = Eigen::Vector3d(-std::sin(angle), std::cos(angle), 0.0);
  pose.translation() = tcp_world - pose.linear() * gripper.tcp;
  return pose;
}

GraspSet primitive_grasps(const WorldObject& object, const GripperGeometry& gripper,
                          const Eigen::Vector3d& from, int directions, double height_above_centre) {
  GraspSet out;
  const double max_width = gripper.max_opening - 2.0 * gripper.clearance;
  for (const auto& shape : object.shapes) {
    const Isometry pose = object.pose * shape.origin;
    const Eigen::Vector3d centre = pose.translation();
    if (!upright(pose)) {
      out.why_none = "'" + object.name + "' is not upright; only upright shapes are grasped";
      continue;
    }
    if (shape.type == Shape::Type::cylinder || shape.type == Shape::Type::capsule) {
      const double width = 2.0 * shape.size.x();
      if (width > max_width) {
        out.why_none = "'" + object.name + "' is " + millimetres(width) +
                       " wide; the gripper opens " + millimetres(gripper.max_opening);
        continue;
      }
      // The pads stay on the side of the object: their centre within its height.
      const double reach = std::max(0.0, shape.size.y() - gripper.pad_half_height);
      const Eigen::Vector3d tcp =
          centre + Eigen::Vector3d(0, 0, std::min(height_above_centre, reach));
      for (int k = 0; k < directions; ++k) {
        const double angle = 2.0 * std::numbers::pi * k / directions;
        const Eigen::Vector3d approach(std::cos(angle), std::sin(angle), 0.0);
        out.grasps.push_back({"side", horizontal_grasp(tcp, approach, gripper), approach, width});
      }
      // From above: the fingers pointing down, the pads on the top of its side, the closing
      // axis turned about the vertical every 720/`directions` degrees.
      const double half_height =
          shape.size.y() + (shape.type == Shape::Type::capsule ? shape.size.x() : 0.0);
      const Eigen::Vector3d top =
          centre + Eigen::Vector3d(0, 0, std::max(0.0, half_height - kTopGraspDepth));
      for (int k = 0; k < directions / 2; ++k) {
        const double angle = 4.0 * std::numbers::pi * k / directions;
        out.grasps.push_back(
            {"top", top_grasp(top, angle, gripper), -Eigen::Vector3d::UnitZ(), width});
      }
    } else if (shape.type == Shape::Type::box) {
      const double reach = std::max(0.0, shape.size.z() - gripper.pad_half_height);
      const Eigen::Vector3d tcp =
          centre + Eigen::Vector3d(0, 0, std::min(height_above_centre, reach));
      bool any = false;
      for (int axis = 0; axis < 2; ++axis) {
        // Closing across `axis` (its width), approaching along the other horizontal axis.
        const double width = 2.0 * shape.size[axis];
        if (width > max_width) continue;
        const Eigen::Vector3d along = pose.linear().col(1 - axis);
        for (double sign : {1.0, -1.0}) {
          out.grasps.push_back({"face", horizontal_grasp(tcp, sign * along, gripper),
                                Eigen::Vector3d(sign * along.x(), sign * along.y(), 0).normalized(),
                                width});
          any = true;
        }
      }
      if (!any) {
        out.why_none = "'" + object.name + "' is at least " +
                       millimetres(2.0 * std::min(shape.size.x(), shape.size.y())) +
                       " wide; the gripper opens " + millimetres(gripper.max_opening);
      }
    } else {
      out.why_none = "'" + object.name + "' has no graspable shape (cylinders and boxes are)";
    }
  }
  // Most direct first: the approach pointing away from `from`, towards the object.
  const Eigen::Vector3d centre = object.pose.translation();
  Eigen::Vector3d facing = centre - from;
  facing.z() = 0.0;
  if (facing.norm() > 1e-9) facing.normalize();
  // Grasps from above after every grasp from the side.
  const auto directness = [&](const Grasp& g) {
    return g.kind == "top" ? -2.0 : g.approach.dot(facing);
  };
  std::stable_sort(out.grasps.begin(), out.grasps.end(),
                   [&](const Grasp& a, const Grasp& b) { return directness(a) > directness(b); });
  if (!out.grasps.empty()) out.why_none.clear();
  return out;
}

}  // namespace porthos::planning
