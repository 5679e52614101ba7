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

#include "porthos/planning/planning_scene.hpp"
#include "sim/sim_loop.hpp"
#include "world/model_composer.hpp"
#include "world/scene_text.hpp"

namespace porthos::world {

// What the world holds now (GET /v1/scene).
struct DescribedObject {
  planning::WorldObject object;  // pose in the world, shapes
  bool added = false;            // added at run time, not from the scene file
  bool dynamic = false;          // free to move
};
struct WorldDescription {
  std::string scene;
  std::vector<DescribedObject> objects;
  std::vector<Attachment> attached;
};

class WorldManager {
 public:
  WorldManager(sim::SimLoop& sim, std::filesystem::path mjcf_dir);

  // All throw Error (404 unknown, 409 conflicts, 422 invalid) without changing anything.
  void add_objects(std::vector<SceneObject> objects, bool replace_existing);
  void remove_object(const std::string& name);
  void attach(const std::string& object, const std::string& link,
              const std::optional<std::vector<std::string>>& touch_links);
  void detach(const std::string& object);

  // Objects known now: scene geometry, added objects, held objects. Reads published snapshots
  // only: it never waits for a change in progress.
  WorldDescription describe() const;
  std::vector<SceneObject> added_objects() const;

  // Objects a single import or change may bring at most, and the world may hold.
  static constexpr std::size_t kMaxObjects = kMaxSceneObjects;

 private:
  using CompositionPtr = std::shared_ptr<const Composition>;
  void apply(const Composition& next, std::map<std::string, std::vector<double>> placed);
  CompositionPtr published() const;
  void check_new_object(const Composition& next, const mjModel& m, const SceneObject& object,
                        bool replace_existing) const;

  sim::SimLoop& sim_;
  const model::ScenePtr base_;  // the scene as loaded: its files and its free bodies' joints
  const std::filesystem::path mjcf_dir_;
  std::mutex change_mutex_;             // serialises changes
  mutable std::mutex published_mutex_;  // guards composition_ (the pointer only)
  CompositionPtr composition_ = std::make_shared<const Composition>();
};

}  // namespace porthos::world
