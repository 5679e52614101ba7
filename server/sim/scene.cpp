#include "sim/scene.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace porthos::sim {

std::filesystem::path resolve_scene_path(std::string_view name_or_path,
                                         const std::filesystem::path& mjcf_dir) {
  const std::string text(name_or_path);
  if (text.find('/') != std::string::npos || text.ends_with(".xml")) return text;
  return mjcf_dir / "scenes" / (text + ".xml");
}

ScenePtr load_scene(std::string_view name_or_path, const std::filesystem::path& mjcf_dir) {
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
  return scene;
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

}  // namespace porthos::sim
