#include "porthos/api/requests.hpp"
#include "routes/routes.hpp"
#include "sim/command_checks.hpp"

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;

void add_command_routes(http::Router& router, Context& context) {
  router.add(Method::post, "/v1/base/velocity",
             [&context](const Request& request, Responder respond) {
               auto command = api::parse_base_velocity(json_body(request));
               sim::check_command(*context.sim.scene(), command);
               context.sim.submit(
                   [command](sim::Simulation& simulation) {
                     simulation.apply(command);
                     const auto& state = simulation.base().state();
                     return nlohmann::json{{"v", command.v},
                                           {"omega", command.omega},
                                           {"has_duration", state.has_duration},
                                           {"expires_at", state.expires_at}};
                   },
                   respond_with(std::move(respond)));
             });

  router.add(Method::post, "/v1/arm/joints", [&context](const Request& request, Responder respond) {
    auto command = api::parse_arm_joints(json_body(request));
    sim::check_command(*context.sim.scene(), command);
    context.sim.submit(
        [command](sim::Simulation& simulation) {
          simulation.apply(command);
          nlohmann::json targets = nlohmann::json::object();
          for (const auto& [name, position] : command.positions) targets[name] = position;
          return nlohmann::json{{"targets", targets}};
        },
        respond_with(std::move(respond)));
  });

  router.add(Method::post, "/v1/gripper", [&context](const Request& request, Responder respond) {
    auto command = api::parse_gripper(json_body(request));
    sim::check_command(*context.sim.scene(), command);
    context.sim.submit(
        [command](sim::Simulation& simulation) {
          simulation.apply(command);
          const auto& robot = simulation.scene().robot;
          const double opening = simulation.arm().goal(robot.claw_right_index()) -
                                 simulation.arm().goal(robot.claw_left_index());
          return nlohmann::json{{"target_opening", opening}};
        },
        respond_with(std::move(respond)));
  });
}

}  // namespace porthos::routes
