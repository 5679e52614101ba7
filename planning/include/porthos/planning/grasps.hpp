#pragma once
// Grasps of primitive shapes for a two-finger parallel gripper: where the end effector (link7)
// must be to hold an object, and where to start the straight approach from. Pure geometry; the
// caller filters them by IK and collision (pick tasks, server/tasks/).
//
// The gripper's frame (link7): the fingers point along +y and close along x; the tool centre
// point between the pads sits at `tcp` in it.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "porthos/planning/planning_scene.hpp"

namespace porthos::planning {

struct GripperGeometry {
  Eigen::Vector3d tcp{-0.0091826, 0.0665, 0.0};  // m, in link7 (site gripper_tcp)
  double max_opening = 0.034;                    // m between the pads
  double pad_half_height = 0.01;                 // m, the pads' extent along link7 z
  double clearance = 0.002;  // m the open pads must leave on each side of the object
};

// How far below a cylinder's top the pads' centre is in a grasp from above (m).
constexpr double kTopGraspDepth = 0.015;

struct Grasp {
  std::string kind;  // "side" (around a vertical axis), "top" (from above), "face" (a box's sides)
  Isometry end_effector;     // link7 in the world
  Eigen::Vector3d approach;  // unit, world: the direction the fingers move in
  double width = 0.0;        // m between the pads when they touch the object
};

// The grasps of `object` (world frame), or why there are none ("the can is 0.06 m wide; the
// gripper opens 0.034 m"). Upright cylinders: around the axis every 360/`directions` degrees, the
// pads `height_above_centre` above the centre (kept on the object), and from above (kind "top",
// the pads' centre kTopGraspDepth below the top) with the closing axis every 720/`directions`
// degrees. Upright boxes: through each pair of opposite side faces narrower than the jaw, from
// both sides. Side grasps ordered by how directly they face `from` (e.g. the arm's shoulder),
// most direct first; grasps from above last.
struct GraspSet {
  std::vector<Grasp> grasps;
  std::string why_none;
};
GraspSet primitive_grasps(const WorldObject& object, const GripperGeometry& gripper,
                          const Eigen::Vector3d& from, int directions = 16,
                          double height_above_centre = 0.033);

// link7 where its tool centre point is at `tcp_world`, fingers pointing down, closing along the
// horizontal direction at `angle` (rad) from world x.
Isometry top_grasp(const Eigen::Vector3d& tcp_world, double angle, const GripperGeometry& gripper);

// link7 where its tool centre point is at `tcp_world`, fingers along `approach` (horizontal),
// closing horizontally.
Isometry horizontal_grasp(const Eigen::Vector3d& tcp_world, const Eigen::Vector3d& approach,
                          const GripperGeometry& gripper);

}  // namespace porthos::planning
