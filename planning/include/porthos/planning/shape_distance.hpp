#pragma once
// How far a point is from a primitive shape's surface, in closed form: how the server decides
// that an object is between the gripper's fingers before it lets the gripper hold it.

#include <Eigen/Geometry>

#include "porthos/planning/robot_model.hpp"

namespace porthos::planning {

// Distance (m) from `point` to `shape` placed at `shape_pose * shape.origin`, 0 when the point is
// inside. Planes: the distance above the plane.
double point_to_shape_distance(const Shape& shape, const Isometry& shape_pose,
                               const Eigen::Vector3d& point);

}  // namespace porthos::planning
