// Every JSON request parser of the API, on arbitrary bodies. The first byte picks the route
// family; the rest is the body.

#include <functional>
#include <vector>

#include "fuzz_support.hpp"
#include "porthos/api/base_requests.hpp"
#include "porthos/api/perception_requests.hpp"
#include "porthos/api/planning_requests.hpp"
#include "porthos/api/requests.hpp"
#include "porthos/api/scene_requests.hpp"
#include "porthos/api/task_requests.hpp"

using namespace porthos;
using api::Json;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const std::vector<std::function<void(const Json&)>> parsers = {
      [](const Json& j) { api::parse_plan(j); },
      [](const Json& j) {
        const auto plan = api::parse_plan(j);
        api::parse_base_plan_options(plan.base_options);
      },
      [](const Json& j) { api::parse_execute(j); },
      [](const Json& j) { api::parse_base_execute_options(api::parse_execute(j).base_options); },
      [](const Json& j) { api::parse_ik(j); },
      [](const Json& j) { api::parse_collision_check(j); },
      [](const Json& j) { api::parse_object_request(j); },
      [](const Json& j) { api::parse_attach(j); },
      [](const Json& j) { api::parse_detach(j); },
      [](const Json& j) { api::parse_base_velocity(j); },
      [](const Json& j) { api::parse_arm_joints(j); },
      [](const Json& j) { api::parse_gripper(j); },
      [](const Json& j) { api::parse_step(j); },
      [](const Json& j) { api::parse_reset(j); },
      [](const Json& j) { api::parse_rate(j); },
      [](const Json& j) { api::parse_control_config(j); },
      [](const Json& j) { api::parse_kinect_config(j); },
      [](const Json& j) { api::parse_octomap_config(j); },
      [](const Json& j) { api::parse_pick_task(j); },
      [](const Json& j) { api::parse_place_task(j); },
  };
  const auto& parse = parsers[data[0] % parsers.size()];
  fuzz::expect_only_errors([&] { parse(api::parse_object(fuzz::text(data + 1, size - 1))); });
  return 0;
}
