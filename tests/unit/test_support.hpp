#pragma once
// Shared helpers of the unit tests: the real MJCF scenes, the real Simulation.

#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "model/scene.hpp"
#include "sim/simulation.hpp"

namespace porthos::test {

// Scenes are immutable: each is loaded once per test run (loading computes the robot's ACM).
inline model::ScenePtr scene(const std::string& name = "empty") {
  static bool handlers = (model::install_mujoco_handlers(), true);
  (void)handlers;
  static std::map<std::string, model::ScenePtr> cache;
  auto& entry = cache[name];
  if (!entry) entry = model::load_scene(name, PORTHOS_MJCF_DIR);
  return entry;
}

inline void run(sim::Simulation& simulation, double seconds) {
  const auto steps = static_cast<long>(std::llround(seconds / simulation.timestep()));
  for (long i = 0; i < steps; ++i) simulation.step();
}

inline sim::StateSnapshot snapshot(sim::Simulation& simulation) {
  sim::StateSnapshot s;
  simulation.fill_snapshot(s);
  return s;
}

inline double angle_difference(double a, double b) {
  return std::remainder(a - b, 2 * std::numbers::pi);
}

}  // namespace porthos::test
