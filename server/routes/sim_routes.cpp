#include "porthos/api/requests.hpp"
#include "routes/routes.hpp"
#include "sim/command_checks.hpp"

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;

namespace {

nlohmann::json run_state_json(const sim::RunState& state) { return {{"paused", state.paused}}; }

struct ResetReport {
  double sim_time = 0.0;
  std::string keyframe;
};

}  // namespace

void add_sim_routes(http::Router& router, Context& context) {
  router.add(Method::post, "/v1/sim/pause",
             [&context](const Request& request, const Responder& respond) {
               api::ObjectReader(json_body(request)).finish();
               context.sim.pause(respond_with<sim::RunState>(respond, run_state_json));
             });

  router.add(Method::post, "/v1/sim/resume",
             [&context](const Request& request, const Responder& respond) {
               api::ObjectReader(json_body(request)).finish();
               context.sim.resume(respond_with<sim::RunState>(respond, run_state_json));
             });

  router.add(
      Method::post, "/v1/sim/step", [&context](const Request& request, const Responder& respond) {
        const auto command = api::parse_step(json_body(request));
        sim::check_steps(command.steps);
        context.sim.step(command.steps,
                         respond_with<sim::StepReport>(respond, [](const sim::StepReport& r) {
                           return nlohmann::json{{"sim_time", r.sim_time}, {"step", r.step}};
                         }));
      });

  router.add(
      Method::post, "/v1/sim/reset", [&context](const Request& request, const Responder& respond) {
        const auto command = api::parse_reset(json_body(request));
        sim::check_keyframe(*context.sim.scene(), command.keyframe);
        context.sim.call(
            [command](sim::Simulation& simulation) {
              simulation.reset(command.keyframe);
              const std::string keyframe = command.keyframe.value_or("home");
              const bool found = model::find_keyframe(*simulation.scene().model, keyframe) >= 0;
              return ResetReport{simulation.time(), found ? keyframe : std::string("qpos0")};
            },
            respond_with<ResetReport>(respond, [](const ResetReport& r) {
              return nlohmann::json{{"sim_time", r.sim_time}, {"keyframe", r.keyframe}};
            }));
      });

  router.add(Method::put, "/v1/sim/rate",
             [&context](const Request& request, const Responder& respond) {
               const sim::RateSetting rate{api::parse_rate(json_body(request)).rtf};
               sim::check_rate(rate);
               context.sim.set_rate(
                   rate.rtf, respond_with<sim::RateSetting>(respond, [](const sim::RateSetting& r) {
                     return nlohmann::json{
                         {"rtf", r.rtf ? nlohmann::json(*r.rtf) : nlohmann::json("max")}};
                   }));
             });
}

}  // namespace porthos::routes
