#pragma once
// Shapes of the planning model as FCL collision geometry, shared by the arm's and the base's
// collision checkers.

#include <memory>

#include <fcl/geometry/collision_geometry.h>

#include "porthos/planning/robot_model.hpp"

namespace porthos::planning {

// A half-space's infinite bounding box breaks FCL's dynamic AABB tree: planes become a wide slab
// of this half depth below their surface.
constexpr double kPlaneHalfWidth = 500.0;  // m
constexpr double kPlaneHalfDepth = 0.5;    // m

// `shape` grown by `padding` (m) on every side.
std::shared_ptr<fcl::CollisionGeometryd> make_geometry(const Shape& shape, double padding);

}  // namespace porthos::planning
