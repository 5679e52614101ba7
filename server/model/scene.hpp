#pragma once
// A loaded world: the compiled MuJoCo model of a scene file and where the robot sits in it.
// Immutable after loading and shared by every thread that needs the model.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "model/mujoco_ptr.hpp"
#include "model/robot_layout.hpp"
#include "porthos/planning/acm.hpp"
#include "porthos/planning/robot_model.hpp"

namespace porthos::model {

// A body held by a robot link (see world/model_composer.hpp).
struct AttachedBody {
  std::string name;
  std::string link;
  std::vector<std::string> touch_links;
};

struct Scene {
  std::string name;            // "empty", or the file's stem for a path
  std::filesystem::path path;  // the scene's MJCF file
  ModelPtr model;
  RobotLayout robot;
  std::string compiler_warnings;  // MuJoCo's messages for a model that compiled anyway

  // The planners' view of the robot, built from the same model, and its collision matrix.
  std::shared_ptr<const planning::RobotModel> planning_robot;
  std::shared_ptr<const planning::AllowedCollisionMatrix> acm;
  std::vector<int> variable_qpos;  // qpos address of each planning variable
  std::vector<int> world_bodies;   // bodies outside the robot with collision geoms (world first)
  std::vector<AttachedBody> attached;  // bodies under robot links that are not the robot
};
using ScenePtr = std::shared_ptr<const Scene>;

// A scene name ("table_can") resolves to <mjcf_dir>/scenes/<name>.xml; anything with a slash or
// an .xml suffix is a path. Throws std::runtime_error with MuJoCo's message when it fails.
std::filesystem::path resolve_scene_path(std::string_view name_or_path,
                                         const std::filesystem::path& mjcf_dir);
// `same_robot`: a scene with the same robot, whose planning model and ACM are reused (computing
// the ACM takes about half a second).
ScenePtr load_scene(std::string_view name_or_path, const std::filesystem::path& mjcf_dir,
                    const Scene* same_robot = nullptr);

// Fills the planning fields of a freshly compiled scene.
void attach_planning_model(Scene& scene, const Scene* same_robot = nullptr);

// The scene names available under <mjcf_dir>/scenes.
std::vector<std::string> list_scenes(const std::filesystem::path& mjcf_dir);

// Id of keyframe `name`, or -1.
int find_keyframe(const mjModel& model, std::string_view name);

}  // namespace porthos::model
