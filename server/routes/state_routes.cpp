#include "porthos/api/requests.hpp"
#include "routes/json_views.hpp"
#include "routes/routes.hpp"
#include "routes/state_document_cache.hpp"
#include "sim/command_checks.hpp"

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;
using http::Response;

void add_state_routes(http::Router& router, Context& context) {
  auto cache = std::make_shared<StateDocumentCache>();
  router.add(Method::get, "/v1/state", [&context, cache](const Request&, const Responder& respond) {
    respond(Response::shared(cache->document(context.sim.latest()), "application/json"));
  });

  router.add(Method::get, "/v1/control", [&context](const Request&, const Responder& respond) {
    respond(Response::json(control_json(*context.sim.latest())));
  });

  router.add(
      Method::put, "/v1/control", [&context](const Request& request, const Responder& respond) {
        const auto config = api::parse_control_config(json_body(request));
        const sim::ControlSettings settings{config.arm_mode, config.slip_compensation,
                                            config.watchdog_timeout, config.odometry_heading};
        sim::check_control(settings);
        context.sim.call(
            [settings](sim::Simulation& simulation) {
              simulation.apply(settings);
              sim::StateSnapshot snapshot;
              simulation.fill_snapshot(snapshot);
              return snapshot;
            },
            respond_with<sim::StateSnapshot>(respond, control_json));
      });
}

}  // namespace porthos::routes
