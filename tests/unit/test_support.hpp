#pragma once
// Shared helpers of the unit tests: the real MJCF scenes, the real Simulation.

#include <algorithm>
#include <cmath>
#include <cstdlib>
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

// How much slower than a release build on an idle machine this run may be (scripts/sanitize.sh
// sets PORTHOS_TEST_SLOWDOWN): wall-clock budgets in tests are scaled by it.
inline double slowdown() {
  const char* text = std::getenv("PORTHOS_TEST_SLOWDOWN");
  return text != nullptr ? std::max(1.0, std::atof(text)) : 1.0;
}

inline double angle_difference(double a, double b) {
  return std::remainder(a - b, 2 * std::numbers::pi);
}

}  // namespace porthos::test
