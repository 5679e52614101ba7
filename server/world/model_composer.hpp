#pragma once
// Builds the MuJoCo model of a scene file plus run-time changes: added objects (new bodies in the
// world) and attachments (a body moved under a robot link, its free joint removed). Keyframes are
// rebuilt by joint name, so a scene's "home" still holds when joints come and go.
//
// The scene's XML is read with tinyxml2 (includes expanded as MuJoCo does, relative to the main
// file), edited, and compiled from memory under the scene's directory, so relative asset paths
// keep working.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "model/scene.hpp"
#include "world/scene_object.hpp"

namespace porthos::world {

struct Composition {
  std::vector<SceneObject> objects;
  std::vector<Attachment> attachments;
  // Free bodies whose keyframe poses become these (joint name -> qpos), e.g. an object dropped
  // where the gripper let it go. Others keep the base scene's keyframes.
  std::map<std::string, std::vector<double>> keyframe_overrides;
};

// Throws std::runtime_error with MuJoCo's or the parser's message.
model::ScenePtr compose_scene(const std::filesystem::path& scene_file,
                              const std::filesystem::path& mjcf_dir, const Composition& composition,
                              const model::Scene* same_robot);

}  // namespace porthos::world
