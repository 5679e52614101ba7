#pragma once
// A loaded world: the compiled MuJoCo model of a scene file and where the robot sits in it.
// Immutable after loading and shared by every thread that needs the model.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sim/mujoco_ptr.hpp"
#include "sim/robot_layout.hpp"

namespace porthos::sim {

struct Scene {
  std::string name;             // "empty", or the file's stem for a path
  std::filesystem::path path;   // the scene's MJCF file
  ModelPtr model;
  RobotLayout robot;
  std::string compiler_warnings;  // MuJoCo's messages for a model that compiled anyway
};
using ScenePtr = std::shared_ptr<const Scene>;

// A scene name ("table_can") resolves to <mjcf_dir>/scenes/<name>.xml; anything with a slash or
// an .xml suffix is a path. Throws std::runtime_error with MuJoCo's message when it fails.
std::filesystem::path resolve_scene_path(std::string_view name_or_path,
                                         const std::filesystem::path& mjcf_dir);
ScenePtr load_scene(std::string_view name_or_path, const std::filesystem::path& mjcf_dir);

// The scene names available under <mjcf_dir>/scenes.
std::vector<std::string> list_scenes(const std::filesystem::path& mjcf_dir);

// Id of keyframe `name`, or -1.
int find_keyframe(const mjModel& model, std::string_view name);

}  // namespace porthos::sim
