#include "porthos/planning/shape_distance.hpp"

#include <algorithm>
#include <cmath>

namespace porthos::planning {

double point_to_shape_distance(const Shape& shape, const Isometry& shape_pose,
                               const Eigen::Vector3d& point) {
  const Eigen::Vector3d p = (shape_pose * shape.origin).inverse() * point;  // in the shape's frame
  const Eigen::Vector3d& s = shape.size;
  switch (shape.type) {
    case Shape::Type::box:
      return (p.cwiseAbs() - s).cwiseMax(0.0).norm();
    case Shape::Type::sphere:
      return std::max(0.0, p.norm() - s.x());
    case Shape::Type::cylinder: {
      const double radial = std::max(0.0, std::hypot(p.x(), p.y()) - s.x());
      const double axial = std::max(0.0, std::abs(p.z()) - s.y());
      return std::hypot(radial, axial);
    }
    case Shape::Type::capsule: {
      const double z = std::clamp(p.z(), -s.y(), s.y());
      return std::max(0.0, (p - Eigen::Vector3d(0, 0, z)).norm() - s.x());
    }
    case Shape::Type::plane:
      return std::max(0.0, p.z());
  }
  return 0.0;
}

}  // namespace porthos::planning
