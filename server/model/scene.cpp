#include "model/scene.hpp"

#include <algorithm>
#include <array>
#include <set>
#include <stdexcept>

#include "porthos/planning/robot_model_mujoco.hpp"

namespace porthos::model {

std::filesystem::path resolve_scene_path(std::string_view name_or_path,
                                         const std::filesystem::path& mjcf_dir) {
  const std::string text(name_or_path);
  if (text.find('/') != std::string::npos || text.ends_with(".xml")) return text;
  return mjcf_dir / "scenes" / (text + ".xml");
}

ScenePtr load_scene(std::string_view name_or_path, const std::filesystem::path& mjcf_dir,
                    const Scene* same_robot) {
  const auto path = resolve_scene_path(name_or_path, mjcf_dir);
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("scene '" + std::string(name_or_path) + "' not found (looked for " +
                             path.string() + ")");
  }
  std::array<char, 2048> message{};
  mjModel* raw = mj_loadXML(path.c_str(), nullptr, message.data(), message.size());
  if (raw == nullptr) {
    throw std::runtime_error("cannot load scene " + path.string() + ": " + message.data());
  }
  auto scene = std::make_shared<Scene>();
  scene->model = adopt_model(raw);
  scene->name = path.stem().string();
  scene->path = path;
  scene->compiler_warnings = message.data();
  scene->robot = RobotLayout::from_model(*scene->model);
  attach_planning_model(*scene, same_robot);
  return scene;
}

void attach_planning_model(Scene& scene, const Scene* same_robot) {
  const mjModel& model = *scene.model;
  if (same_robot != nullptr && same_robot->planning_robot) {
    scene.planning_robot = same_robot->planning_robot;
    scene.acm = same_robot->acm;
  } else {
    std::set<std::string> held;
    for (const auto& body : scene.attached) held.insert(body.name);
    scene.planning_robot = std::make_shared<const planning::RobotModel>(
        planning::robot_model_from_mujoco(model, "base_link", held));
    scene.acm = std::make_shared<const planning::AllowedCollisionMatrix>(
        planning::compute_acm(*scene.planning_robot));
  }
  scene.variable_qpos.clear();
  for (const auto& variable : scene.planning_robot->variables()) {
    const int joint = mj_name2id(&model, mjOBJ_JOINT, variable.name.c_str());
    if (joint < 0) throw std::runtime_error("model lost joint '" + variable.name + "'");
    scene.variable_qpos.push_back(model.jnt_qposadr[joint]);
  }
  scene.world_bodies.clear();
  const int root = model.body_rootid[scene.robot.base_body()];
  for (int b = 0; b < model.nbody; ++b) {
    if (b != 0 && model.body_rootid[b] == root) continue;
    bool collides = false;
    for (int g = model.body_geomadr[b]; g >= 0 && g < model.body_geomadr[b] + model.body_geomnum[b];
         ++g) {
      collides = collides || model.geom_contype[g] != 0 || model.geom_conaffinity[g] != 0;
    }
    if (collides) scene.world_bodies.push_back(b);
  }
}

std::vector<std::string> list_scenes(const std::filesystem::path& mjcf_dir) {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(mjcf_dir / "scenes", error)) {
    if (entry.path().extension() == ".xml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

int find_keyframe(const mjModel& model, std::string_view name) {
  return mj_name2id(&model, mjOBJ_KEY, std::string(name).c_str());
}

}  // namespace porthos::model
