#pragma once
// The Foxglove channels' messages, JSON-encoded after @foxglove/schemas (FrameTransforms,
// SceneUpdate) and a JointState of our own (Foxglove has none), with their JSON Schemas.
// Frames are MuJoCo's bodies by name ("world", "base_link", "link1", ..., "can"), each relative
// to its parent body, plus "kinect" (the camera, MuJoCo's convention: looking along -z, y up)
// and "kinect_optical" (z forward, y down, as image consumers expect). Times are simulated time.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <octomap/OcTree.h>
#include <nlohmann/json.hpp>

#include "sim/snapshot.hpp"

namespace porthos::routes {

// A time as Foxglove's {"sec", "nsec"} (simulated seconds), and its JSON Schema.
nlohmann::json foxglove_time(double seconds);
nlohmann::json foxglove_time_schema();

struct FoxgloveChannel {
  int id = 0;
  std::string topic;
  std::string schema_name;
  std::string schema;  // JSON Schema text
};

// Every channel the server advertises, with fixed ids.
const std::vector<FoxgloveChannel>& foxglove_channels();
enum FoxgloveChannelId {
  kTfChannel = 1,
  kJointStatesChannel,
  kSceneChannel,
  kOctomapChannel,
  kJobsChannel,
  kKinectRgbChannel,
  kKinectDepthChannel,
  kKinectCalibrationChannel
};

// `posed`: mj_kinematics of the snapshot's qpos on its scene's model.
std::string transforms_json(const sim::StateSnapshot& snapshot, const mjModel& model,
                            const mjData& posed);
std::string joint_states_json(const sim::StateSnapshot& snapshot);
// Every body's collision geometry, in its own frame (frame_locked, so /tf moves it), and
// `plan_path` (the latest plan's gripper or base path, world frame) as a line.
std::string scene_update_json(const sim::StateSnapshot& snapshot, const mjModel& model,
                              const std::vector<std::array<double, 3>>& plan_path);
// The occupied voxels as cubes in the world frame.
std::string octomap_update_json(const octomap::OcTree* tree, double sim_time);

}  // namespace porthos::routes
