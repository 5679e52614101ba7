#pragma once
// URDF for ROS tools: the RobotModel written as URDF, and a RobotModel read from URDF (urdfdom).
// URDF has no groups or end effector: they are given when reading.

#include <map>
#include <string>
#include <vector>

#include "porthos/planning/robot_model.hpp"

namespace porthos::planning {

std::string to_urdf(const RobotModel& model);

// Throws std::runtime_error when the text does not parse or uses shapes other than boxes,
// cylinders and spheres (meshes are skipped: no collision shape).
RobotModel robot_model_from_urdf(const std::string& urdf,
                                 const std::map<std::string, std::vector<std::string>>& groups,
                                 const std::string& end_effector);

}  // namespace porthos::planning
