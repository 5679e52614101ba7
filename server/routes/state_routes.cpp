#include "porthos/api/requests.hpp"
#include "routes/json_views.hpp"
#include "routes/routes.hpp"

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;
using http::Response;

namespace {

nlohmann::json control_json(const sim::StateSnapshot& s) {
  return {{"arm_mode", s.arm_mode},
          {"slip_compensation", s.slip_compensation},
          {"watchdog_timeout", s.watchdog_timeout},
          {"odometry_heading", s.odometry_heading}};
}

}  // namespace

void add_state_routes(http::Router& router, Context& context) {
  router.add(Method::get, "/v1/state", [&context](const Request&, Responder respond) {
    respond(Response::json(state_json(*context.sim.latest(), *context.sim.scene())));
  });

  router.add(Method::get, "/v1/control", [&context](const Request&, Responder respond) {
    respond(Response::json(control_json(*context.sim.latest())));
  });

  router.add(Method::put, "/v1/control", [&context](const Request& request, Responder respond) {
    auto config = api::parse_control_config(json_body(request));
    context.sim.submit(
        [config](sim::Simulation& simulation) {
          simulation.apply(config);
          sim::StateSnapshot snapshot;
          simulation.fill_snapshot(snapshot);
          return control_json(snapshot);
        },
        respond_with(std::move(respond)));
  });
}

}  // namespace porthos::routes
