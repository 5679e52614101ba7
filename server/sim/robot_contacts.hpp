#pragma once
// The robot's contacts that matter to a user: any robot geom touching something outside the
// robot (the base pushing against a table, the arm resting on an object), leaving out what is
// expected: the wheels on the floor, and the finger pads and what they hold (the gripper reports
// those per finger).

#include <vector>

#include <mujoco/mujoco.h>

#include "model/robot_layout.hpp"
#include "sim/snapshot.hpp"

namespace porthos::sim {

// Summed per (robot body, touched thing), the strongest first, at most `max_pairs`. `held_body`:
// the grasped object's body (-1: none), whose contacts with the robot are expected.
std::vector<RobotContact> robot_contacts(const mjModel& model, const mjData& data,
                                         const model::RobotLayout& robot, int held_body,
                                         std::size_t max_pairs = 16);

}  // namespace porthos::sim
