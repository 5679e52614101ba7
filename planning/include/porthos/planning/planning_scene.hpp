#pragma once
// What a planner plans in: the robot (where its base stands, its current joints, objects it holds),
// the known objects of the world, the latest OctoMap, and which collisions are allowed. An
// immutable snapshot: planners in several threads share it; nothing in it changes under them.

#include <memory>
#include <string>
#include <vector>

#include "porthos/planning/acm.hpp"
#include "porthos/planning/kinematics.hpp"
#include "porthos/planning/robot_model.hpp"

namespace octomap {
class OcTree;
}

namespace porthos::planning {

struct WorldObject {
  std::string name;
  Isometry pose = Isometry::Identity();  // object frame in the world
  std::vector<Shape> shapes;             // poses relative to the object frame
};

// An object held by the robot: it moves with `link` and may touch `touch_links`.
struct AttachedObject {
  std::string name;
  int link = -1;
  Isometry link_to_object = Isometry::Identity();
  std::vector<Shape> shapes;
  std::vector<int> touch_links;
};

struct PlanningScene {
  std::shared_ptr<const RobotModel> robot;
  Isometry base_pose = Isometry::Identity();      // the robot's root link in the world
  JointVector current;                            // joint positions now
  std::vector<WorldObject> objects;               // known geometry
  std::shared_ptr<const octomap::OcTree> octree;  // may be null
  std::vector<AttachedObject> attached;
  std::shared_ptr<const AllowedCollisionMatrix> acm;

  const WorldObject* find_object(const std::string& name) const;
};
using PlanningScenePtr = std::shared_ptr<const PlanningScene>;

}  // namespace porthos::planning
