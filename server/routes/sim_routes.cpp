#include "porthos/api/requests.hpp"
#include "routes/routes.hpp"
#include "sim/command_checks.hpp"

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;

void add_sim_routes(http::Router& router, Context& context) {
  router.add(Method::post, "/v1/sim/pause", [&context](const Request& request, Responder respond) {
    api::ObjectReader(json_body(request)).finish();
    context.sim.pause(respond_with(std::move(respond)));
  });

  router.add(Method::post, "/v1/sim/resume", [&context](const Request& request, Responder respond) {
    api::ObjectReader(json_body(request)).finish();
    context.sim.resume(respond_with(std::move(respond)));
  });

  router.add(Method::post, "/v1/sim/step", [&context](const Request& request, Responder respond) {
    const auto command = api::parse_step(json_body(request));
    sim::check_command(*context.sim.scene(), command);
    context.sim.step(command.steps, respond_with(std::move(respond)));
  });

  router.add(Method::post, "/v1/sim/reset", [&context](const Request& request, Responder respond) {
    const auto command = api::parse_reset(json_body(request));
    sim::check_command(*context.sim.scene(), command);
    context.sim.submit(
        [command](sim::Simulation& simulation) {
          simulation.reset(command.keyframe);
          const mjModel& model = *simulation.scene().model;
          const std::string keyframe = command.keyframe.value_or("home");
          const bool found = sim::find_keyframe(model, keyframe) >= 0;
          return nlohmann::json{{"sim_time", simulation.time()},
                                {"keyframe", found ? keyframe : std::string("qpos0")}};
        },
        respond_with(std::move(respond)));
  });

  router.add(Method::put, "/v1/sim/rate", [&context](const Request& request, Responder respond) {
    const auto command = api::parse_rate(json_body(request));
    sim::check_command(*context.sim.scene(), command);
    context.sim.set_rate(command.rtf, respond_with(std::move(respond)));
  });
}

}  // namespace porthos::routes
