#pragma once
// Builds the planners' immutable PlanningScene from what the server knows at one moment: the
// simulation snapshot (robot joints, base pose, the world's bodies), the MuJoCo model's geometry
// (the known objects) and the latest OctoMap snapshot.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "porthos/planning/planning_scene.hpp"
#include "sim/snapshot.hpp"

namespace octomap {
class OcTree;
}

namespace porthos::world {

// The robot's joint vector (planning variables) in a snapshot.
planning::JointVector joint_vector(const model::Scene& scene, const sim::StateSnapshot& state);

// The robot's root (base_link) pose in the world.
planning::Isometry base_pose(const model::Scene& scene, const sim::StateSnapshot& state);

planning::PlanningScenePtr build_planning_scene(
    const sim::StateSnapshot& state, std::shared_ptr<const octomap::OcTree> octree,
    std::vector<planning::AttachedObject> attached = {});

// The objects the robot holds (Scene::attached) as the planners see them.
std::vector<planning::AttachedObject> attached_objects(const model::Scene& scene);

// The object the fingers grasp (StateSnapshot::held_body), attached to link7 where it is now,
// touching link7 and the fingers: plans carry it until the gripper lets go.
std::optional<planning::AttachedObject> grasped_object(const model::Scene& scene,
                                                       const sim::StateSnapshot& state);

// The known objects only (names: body name, or geom name for the world body's geoms).
std::vector<planning::WorldObject> world_objects(const model::Scene& scene,
                                                 const sim::StateSnapshot& state);

}  // namespace porthos::world
