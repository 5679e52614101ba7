#include "fcl_geometry.hpp"

#include <stdexcept>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

namespace porthos::planning {

std::shared_ptr<fcl::CollisionGeometryd> make_geometry(const Shape& shape, double padding) {
  const Eigen::Vector3d& s = shape.size;
  switch (shape.type) {
    case Shape::Type::box:
      return std::make_shared<fcl::Boxd>(2 * (s.x() + padding), 2 * (s.y() + padding),
                                         2 * (s.z() + padding));
    case Shape::Type::cylinder:
      return std::make_shared<fcl::Cylinderd>(s.x() + padding, 2 * (s.y() + padding));
    case Shape::Type::capsule:
      return std::make_shared<fcl::Capsuled>(s.x() + padding, 2 * s.y());
    case Shape::Type::sphere:
      return std::make_shared<fcl::Sphered>(s.x() + padding);
    case Shape::Type::plane:
      return std::make_shared<fcl::Boxd>(2 * kPlaneHalfWidth, 2 * kPlaneHalfWidth,
                                         2 * kPlaneHalfDepth);
  }
  throw std::logic_error("unknown shape type");
}

}  // namespace porthos::planning
