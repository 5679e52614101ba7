#pragma once
// What a moving part of the robot touched outside the robot, from MuJoCo's contacts of the step.

#include <functional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace porthos::execution {

// Adds "robot body/other" (once each) to `seen` for every contact between a robot body that
// `moving` accepts and something outside the robot; `other` is the body's name, or the geom's for
// the world body's geoms (floor, walls). Planes (the floor) are skipped when `skip_planes`.
void record_contacts(const mjModel& model, const mjData& data, int robot_root,
                     const std::function<bool(int body)>& moving, bool skip_planes,
                     std::vector<std::string>& seen);

}  // namespace porthos::execution
