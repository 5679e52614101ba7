// POST /v1/tasks/pick and /v1/tasks/place: parse -> check (on the task runner's checking thread:
// IK, base placement) -> start the task's job -> 202 with it (or its end with "wait": true).

#include "porthos/api/task_requests.hpp"
#include "routes/job_views.hpp"
#include "routes/routes.hpp"
#include "tasks/task_runner.hpp"

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;

namespace {

// Runs `start` on the task runner's checking thread and answers with the job it starts, or
// its Error.
void start_task(tasks::TaskRunner& tasks, std::function<jobs::JobPtr()> start, bool wait,
                const Responder& respond) {
  tasks.submit(std::move(start), respond_job(respond, wait));
}

tasks::TaskRunner& runner(Context& context) {
  if (context.tasks == nullptr) throw Error(ErrorCode::unavailable, "tasks are not available");
  return *context.tasks;
}

}  // namespace

void add_task_routes(http::Router& router, Context& context) {
  router.add(
      Method::post, "/v1/tasks/pick", [&context](const Request& request, const Responder& respond) {
        const auto body = json_body(request);
        const auto spec = api::parse_pick_task(body);
        auto& tasks = runner(context);
        tasks::PickRequest pick;
        pick.object = spec.object;
        pick.force = spec.force;
        pick.timeout = spec.timeout;
        if (spec.grasp) {
          const auto& [p, q] = *spec.grasp;
          planning::Isometry tcp = planning::Isometry::Identity();
          tcp.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
          tcp.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).toRotationMatrix();
          pick.grasp = tcp;
        }
        start_task(
            tasks, [&tasks, pick, body] { return tasks.pick(pick, body); }, spec.wait, respond);
      });

  router.add(Method::post, "/v1/tasks/place",
             [&context](const Request& request, const Responder& respond) {
               const auto body = json_body(request);
               const auto spec = api::parse_place_task(body);
               auto& tasks = runner(context);
               tasks::PlaceRequest place{spec.object, spec.position, spec.timeout};
               start_task(
                   tasks, [&tasks, place, body] { return tasks.place(place, body); }, spec.wait,
                   respond);
             });
}

}  // namespace porthos::routes
