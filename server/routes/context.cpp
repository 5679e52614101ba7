#include "routes/context.hpp"

#include "porthos/api/json_input.hpp"
#include "routes/job_views.hpp"
#include "routes/routes.hpp"

namespace porthos::routes {

motion::MotionService::Accepted respond_job(http::Responder respond, bool wait,
                                            FieldSelection fields) {
  return [respond = std::move(respond), wait,
          fields = std::move(fields)](Result<jobs::JobPtr> accepted) {
    if (!accepted.ok()) {
      respond(http::Response::error(accepted.error()));
      return;
    }
    const auto& job = accepted.value();
    if (wait) {
      job->on_finished([respond, fields](const jobs::Job& done) {
        respond(http::Response::json(select_fields(job_json(done.view()), fields)));
      });
      return;
    }
    auto response = http::Response::json(select_fields(job_json(job->view()), fields), 202);
    response.headers.emplace_back("Location", "/v1/jobs/" + job->id());
    respond(std::move(response));
  };
}

jobs::JobPtr find_job(const Context& context, const std::string& id) {
  auto job = context.jobs.find(id);
  if (!job) throw Error(ErrorCode::unknown_job, "no job '" + id + "'");
  return job;
}

api::Json json_body(const http::Request& request) { return api::parse_object(request.body); }

void add_all_routes(http::Router& router, Context& context) {
  add_meta_routes(router, context);
  add_state_routes(router, context);
  add_command_routes(router, context);
  add_sim_routes(router, context);
  add_render_routes(router, context);
  add_octomap_routes(router, context);
  add_plan_routes(router, context);
  add_execute_routes(router, context);
  add_scene_routes(router, context);
  add_task_routes(router, context);
  if (context.live != nullptr) {
    add_stream_routes(router, context);
    add_foxglove_routes(router, context);
    add_viewer_routes(router, context);
  }
}

}  // namespace porthos::routes
