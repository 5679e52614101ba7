#pragma once
// The world's run-time changes: objects added or removed, objects attached to or detached from a
// robot link. Each change rebuilds the MuJoCo model (world/model_composer.hpp) and swaps it into
// the simulation, which carries its state over, so the objects exist for the planners, the
// physics and the Kinect alike.
//
// Changes are applied one at a time: each waits until the simulation has taken the new model.

#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "porthos/api/error.hpp"
#include "sim/sim_loop.hpp"
#include "world/model_composer.hpp"

namespace porthos::world {

class WorldManager {
 public:
  WorldManager(sim::SimLoop& sim, std::filesystem::path mjcf_dir);

  // All throw api::ApiError (404 unknown, 409 conflicts, 422 invalid) without changing anything.
  void add_objects(std::vector<SceneObject> objects, bool replace_existing);
  void remove_object(const std::string& name);
  void attach(const std::string& object, const std::string& link,
              std::optional<std::vector<std::string>> touch_links);
  void detach(const std::string& object);

  // Objects known now: scene geometry, added objects, held objects.
  nlohmann::json describe() const;
  std::vector<SceneObject> added_objects() const;

 private:
  void apply(const Composition& next, std::map<std::string, std::vector<double>> placed);
  bool is_added(const std::string& name) const;

  sim::SimLoop& sim_;
  const sim::ScenePtr base_;  // the scene as loaded: its files and its free bodies' joints
  const std::filesystem::path mjcf_dir_;
  mutable std::mutex mutex_;   // guards composition_, serialises changes
  Composition composition_;
};

}  // namespace porthos::world
