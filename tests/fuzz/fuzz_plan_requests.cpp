// POST /v1/plan's checks as the route runs them (routes/plan_requests.hpp), then the planners'
// own checks of what the route built (prepare_*: limits, start and goal collisions, IK), on
// arbitrary bodies. The world is table_can with an empty OctoMap, the state at start-up.

#include <variant>

#include "fuzz_support.hpp"
#include "model/scene.hpp"
#include "routes/plan_requests.hpp"
#include "sim/simulation.hpp"
#include "world/planning_scene_builder.hpp"

using namespace porthos;

namespace {

struct World {
  model::ScenePtr scene;
  planning::PlanningScenePtr planning;
};

const World& planning_world() {
  static const World w = [] {
    model::install_mujoco_handlers();
    World made;
    made.scene = model::load_scene("table_can", PORTHOS_MJCF_DIR);
    sim::Simulation simulation{made.scene};
    sim::StateSnapshot state;
    simulation.fill_snapshot(state);
    made.planning = world::build_planning_scene(state, nullptr);
    return made;
  }();
  return w;
}

void prepare(const planning::PlanningScenePtr& scene, const routes::PlannerRequest& request) {
  if (const auto* arm = std::get_if<planning::ArmPlanRequest>(&request)) {
    planning::prepare_arm_plan(scene, *arm);
  } else if (const auto* base = std::get_if<planning::BasePlanRequest>(&request)) {
    planning::prepare_base_plan(scene, *base);
  } else {
    planning::prepare_whole_body_plan(scene, std::get<planning::WholeBodyPlanRequest>(request));
  }
}

}  // namespace

// Loading the scene (its collision matrix) takes longer under ASan than a run may: done first.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  planning_world();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& w = planning_world();
  fuzz::expect_only_errors([&] {
    const auto body = api::parse_object(fuzz::text(data, size));
    const auto spec = routes::parse_plan_body(body);
    prepare(w.planning,
            routes::planner_request(spec, body, *w.planning, w.scene->robot.drive_limits()));
  });
  return 0;
}
