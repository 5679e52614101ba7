#include <chrono>
#include <string_view>

#include "porthos/api/query_input.hpp"
#include "porthos/planning/urdf.hpp"
#include "routes/json_views.hpp"
#include "routes/routes.hpp"

namespace porthos::embedded {
extern const std::string_view openapi_yaml;
}

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;
using http::Response;

void add_meta_routes(http::Router& router, Context& context) {
  router.add(
      Method::get, "/v1/health",
      [&context](const Request&, const Responder& respond) {
        const auto snapshot = context.sim.latest();
        const double uptime =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - context.started)
                .count();
        respond(Response::json({{"status", "ok"},
                                {"version", PORTHOS_VERSION},
                                {"scene", context.sim.scene()->name},
                                {"sim_time", snapshot->sim_time},
                                {"uptime", uptime},
                                {"events", snapshot->event_count},
                                {"instability_resets", snapshot->instability_resets},
                                {"validation_queue",
                                 {{"pending", context.motion.pending_validations()},
                                  {"capacity", motion::MotionService::kMaxPendingValidations}}}}));
      },
      http::RouteOptions{.public_route = true});

  router.add(
      Method::get, "/v1/events", [&context](const Request& request, const Responder& respond) {
        api::QueryReader in(request.query);
        const auto since = in.integer("since").value_or(0);
        in.finish();
        const auto snapshot = context.sim.latest();
        nlohmann::json events = nlohmann::json::array();
        for (const auto& e : *snapshot->events) {
          if (static_cast<std::int64_t>(e.id) <= since) continue;
          events.push_back(
              {{"id", e.id}, {"sim_time", e.sim_time}, {"kind", e.kind}, {"message", e.message}});
        }
        respond(Response::json({{"count", snapshot->event_count}, {"events", events}}));
      });

  router.add(Method::get, "/v1/robot", [&context](const Request&, const Responder& respond) {
    respond(Response::json(robot_json(*context.sim.scene())));
  });

  router.add(Method::get, "/v1/robot/urdf", [&context](const Request&, const Responder& respond) {
    respond(Response::bytes(planning::to_urdf(*context.sim.scene()->planning_robot),
                            "application/xml"));
  });

  router.add(Method::get, "/openapi.yaml", [](const Request&, const Responder& respond) {
    respond(Response::bytes(std::string(embedded::openapi_yaml), "application/yaml"));
  });
}

}  // namespace porthos::routes
