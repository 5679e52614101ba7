#include "routes/context.hpp"

#include "motion/planning_scene_builder.hpp"
#include "porthos/api/json_input.hpp"

namespace porthos::routes {

sim::ReplyFn respond_with(http::Responder respond, unsigned ok_status) {
  return [respond = std::move(respond), ok_status](sim::CommandReply reply) {
    if (reply.error) {
      respond(http::Response::error(*reply.error));
    } else {
      respond(http::Response::json(reply.body, ok_status));
    }
  };
}

planning::PlanningScenePtr current_planning_scene(Context& context) {
  return motion::build_planning_scene(*context.sim.latest(), context.octomap.latest()->tree);
}

api::Json json_body(const http::Request& request) { return api::parse_object(request.body); }

}  // namespace porthos::routes
