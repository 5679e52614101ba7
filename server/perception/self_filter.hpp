#pragma once
// Self-filtering of depth frames: the pixels that see the robot itself, found by testing their
// points against the robot's collision geometry at the frame's time, slightly padded. Only the
// pixels inside each shape's projected bounding box are tested, so parts out of view cost nothing.

#include <array>
#include <cstdint>
#include <vector>

#include <mujoco/mujoco.h>

#include "model/robot_layout.hpp"
#include "render/frame.hpp"

namespace porthos::perception {

struct RobotShape {
  int type = mjGEOM_BOX;             // mjtGeom: box, cylinder, capsule, sphere, ellipsoid
  std::array<double, 3> position{};  // world
  std::array<double, 9> rotation{};  // world from geom, row-major
  std::array<double, 3> size{};      // MuJoCo geom size
};

// The robot's geoms posed as in `data` (after mj_kinematics).
std::vector<RobotShape> robot_shapes(const mjModel& model, const mjData& data,
                                     const model::RobotLayout& robot);

// True when world point p lies within `padding` of the shape.
bool inside_padded(const RobotShape& shape, const std::array<double, 3>& p, double padding);

// mask[i] = 1 for pixels whose depth point lies on the robot (within padding).
std::vector<std::uint8_t> self_mask(const render::Frame& frame,
                                    const std::vector<RobotShape>& shapes, double padding);

}  // namespace porthos::perception
