#include <sstream>

#include "porthos/api/perception_requests.hpp"
#include "porthos/api/query_input.hpp"
#include "routes/routes.hpp"

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;
using http::Response;

namespace {

nlohmann::json config_json(const perception::OctomapConfig& c) {
  return {{"enabled", c.enabled},
          {"rate_hz", c.rate_hz},
          {"resolution", c.resolution},
          {"prob_hit", c.prob_hit},
          {"prob_miss", c.prob_miss},
          {"clamping_min", c.clamping_min},
          {"clamping_max", c.clamping_max},
          {"max_range", c.max_range},
          {"self_filter_padding", c.self_filter_padding}};
}

nlohmann::json stats_json(const perception::OctomapSnapshot& s) {
  return {{"resolution", s.tree->getResolution()},
          {"leaf_count", s.leaf_count},
          {"occupied_count", s.occupied_count},
          {"memory_bytes", s.memory_bytes},
          {"frames_integrated", s.frames},
          {"version", s.version},
          {"last_frame_sim_time", s.last_frame_sim_time},
          {"last_integration_ms", s.last.milliseconds},
          {"mean_integration_ms", s.mean_integration_ms},
          {"last_frame",
           {{"points", s.last.points},
            {"self_filtered", s.last.self_filtered},
            {"occupied_cells", s.last.occupied_cells},
            {"free_cells", s.last.free_cells}}},
          {"config", config_json(s.config)}};
}

// Answers a service call with the stats it produced (or a 503 when it could not run).
perception::OctomapService::Done respond_stats(const Responder& respond) {
  return [respond](const std::optional<std::string>& error,
                   const perception::OctomapSnapshotPtr& snapshot) {
    if (error || !snapshot) {
      respond(
          Response::error(Error(ErrorCode::octomap_failed, error.value_or("octomap unavailable"))));
      return;
    }
    respond(Response::json(stats_json(*snapshot)));
  };
}

}  // namespace

void add_octomap_routes(http::Router& router, Context& context) {
  router.add(
      Method::get, "/v1/octomap", [&context](const Request& request, const Responder& respond) {
        api::QueryReader in(request.query);
        const std::string format = in.string("format").value_or("bt");
        in.finish();
        if (format != "bt" && format != "ot") {
          throw Error(ErrorCode::invalid_value, "format must be 'bt' (binary) or 'ot' (full)");
        }
        const auto snapshot = context.octomap.latest();
        std::ostringstream out;
        if (format == "bt") {
          snapshot->tree->writeBinaryConst(out);
        } else {
          snapshot->tree->write(out);
        }
        Response response = Response::bytes(out.str(), "application/octet-stream");
        response.headers.emplace_back("X-Octomap-Version", std::to_string(snapshot->version));
        response.headers.emplace_back("Content-Disposition",
                                      "attachment; filename=\"porthos." + format + "\"");
        respond(std::move(response));
      });

  router.add(Method::get, "/v1/octomap/stats",
             [&context](const Request&, const Responder& respond) {
               respond(Response::json(stats_json(*context.octomap.latest())));
             });

  router.add(Method::post, "/v1/octomap/reset",
             [&context](const Request& request, const Responder& respond) {
               api::ObjectReader(json_body(request)).finish();
               context.octomap.reset(respond_stats(respond));
             });

  router.add(Method::post, "/v1/octomap/integrate",
             [&context](const Request& request, const Responder& respond) {
               api::ObjectReader(json_body(request)).finish();
               context.octomap.integrate_now(respond_stats(respond));
             });

  router.add(Method::get, "/v1/octomap/config",
             [&context](const Request&, const Responder& respond) {
               respond(Response::json(config_json(context.octomap.config())));
             });

  router.add(
      Method::put, "/v1/octomap/config",
      [&context](const Request& request, const Responder& respond) {
        const auto change = api::parse_octomap_config(json_body(request));
        auto config = context.octomap.config();
        config.enabled = change.enabled.value_or(config.enabled);
        config.rate_hz = change.rate_hz.value_or(config.rate_hz);
        config.resolution = change.resolution.value_or(config.resolution);
        config.prob_hit = change.prob_hit.value_or(config.prob_hit);
        config.prob_miss = change.prob_miss.value_or(config.prob_miss);
        config.clamping_min = change.clamping_min.value_or(config.clamping_min);
        config.clamping_max = change.clamping_max.value_or(config.clamping_max);
        config.max_range = change.max_range.value_or(config.max_range);
        config.self_filter_padding =
            change.self_filter_padding.value_or(config.self_filter_padding);
        if (config.prob_hit <= 0.5 || config.prob_miss >= 0.5) {
          throw Error(ErrorCode::out_of_range, "prob_hit must be > 0.5 and prob_miss < 0.5");
        }
        if (config.clamping_min >= config.clamping_max) {
          throw Error(ErrorCode::out_of_range, "clamping_min must be below clamping_max");
        }
        context.octomap.configure(config, [respond](const std::optional<std::string>& error,
                                                    const perception::OctomapSnapshotPtr& s) {
          if (error || !s) {
            respond(Response::error(Error(ErrorCode::unavailable, error.value_or("unavailable"))));
          } else {
            respond(Response::json(config_json(s->config)));
          }
        });
      });
}

}  // namespace porthos::routes
