#include <algorithm>
#include <cmath>

#include "porthos/api/planning_requests.hpp"
#include "porthos/api/query_input.hpp"
#include "routes/base_requests.hpp"
#include "routes/job_views.hpp"
#include "routes/routes.hpp"

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;
using http::Response;

namespace {

constexpr std::int64_t kMaxTracePage = 10000;  // samples per GET /v1/jobs/{id}/trace

// An explicit trajectory from the request, velocities and accelerations estimated when missing.
planning::Trajectory trajectory_of(const api::TrajectorySpec& spec) {
  planning::Trajectory t;
  t.time = spec.time;
  t.positions = spec.positions;
  const std::size_t n = spec.time.size();
  const std::size_t dof = spec.joint_names.size();
  t.velocities = spec.velocities;
  if (t.velocities.empty()) {
    t.velocities.assign(n, std::vector<double>(dof, 0.0));
    for (std::size_t k = 1; k + 1 < n; ++k) {
      for (std::size_t j = 0; j < dof; ++j) {
        t.velocities[k][j] = (spec.positions[k + 1][j] - spec.positions[k - 1][j]) /
                             (spec.time[k + 1] - spec.time[k - 1]);
      }
    }
  }
  t.accelerations.assign(n, std::vector<double>(dof, 0.0));
  for (std::size_t k = 1; k + 1 < n; ++k) {
    for (std::size_t j = 0; j < dof; ++j) {
      t.accelerations[k][j] =
          (t.velocities[k + 1][j] - t.velocities[k - 1][j]) / (spec.time[k + 1] - spec.time[k - 1]);
    }
  }
  return t;
}

// The finished, successful plan job `id` names (Error unknown_plan, plan_not_ready, plan_failed).
jobs::JobPtr finished_plan(const Context& context, const std::string& id) {
  auto plan = context.jobs.find(id);
  if (!plan || plan->kind() != jobs::JobKind::plan) {
    throw Error(ErrorCode::unknown_plan, "no plan job '" + id + "'");
  }
  const auto state = plan->state();
  if (!jobs::finished(state)) {
    throw Error(ErrorCode::plan_not_ready,
                "plan " + plan->id() + " is still " + std::string(to_string(state)));
  }
  if (state != jobs::JobState::succeeded) {
    throw Error(ErrorCode::plan_failed, "plan " + plan->id() + " " + std::string(to_string(state)) +
                                            ": nothing to execute");
  }
  return plan;
}

void check_group(const api::ExecuteRequest& spec, MotionGroup plan_group, const std::string& id) {
  if (spec.group && *spec.group != plan_group) {
    throw Error(ErrorCode::wrong_group, "plan " + id + " is a " +
                                            std::string(to_string(plan_group)) + " plan, not a " +
                                            std::string(to_string(*spec.group)) + " plan");
  }
  if (plan_group != MotionGroup::base && spec.controller) {
    throw Error(ErrorCode::wrong_group, "'controller' applies to base plans; plan " + id +
                                            " is a " + std::string(to_string(plan_group)) +
                                            " plan");
  }
}

void execute_plan(Context& context, const api::Json& body, const api::ExecuteRequest& spec,
                  const Responder& respond) {
  const auto plan = finished_plan(context, *spec.plan);
  check_group(spec, plan->group(), plan->id());
  const auto result = plan->result();
  if (plan->group() == MotionGroup::base) {
    const auto& base = std::get<std::shared_ptr<const planning::BasePlanResult>>(result);
    context.motion.execute_base(
        base_execution_request(spec, base, context.sim.scene()->robot.drive_limits()), body,
        respond_job(respond, spec.wait));
    return;
  }
  if (plan->group() == MotionGroup::whole_body) {
    context.motion.execute_whole_body(
        std::get<std::shared_ptr<const planning::WholeBodyPlanResult>>(result), body,
        respond_job(respond, spec.wait));
    return;
  }
  const auto& arm = std::get<std::shared_ptr<const planning::ArmPlanResult>>(result);
  context.motion.execute_arm({arm->trajectory, arm->joint_names, arm}, body,
                             respond_job(respond, spec.wait));
}

void post_execute(Context& context, const Request& request, const Responder& respond) {
  const auto body = json_body(request);
  const auto spec = api::parse_execute(body);
  if (spec.plan) {
    execute_plan(context, body, spec, respond);
    return;
  }
  if (spec.group == MotionGroup::base || spec.controller) {
    throw Error(ErrorCode::wrong_group,
                "explicit trajectories are for the arm; the base executes plans");
  }
  context.motion.execute_arm(
      {trajectory_of(*spec.trajectory), spec.trajectory->joint_names, /*plan=*/nullptr}, body,
      respond_job(respond, spec.wait));
}

}  // namespace

void add_execute_routes(http::Router& router, Context& context) {
  router.add(Method::post, "/v1/execute",
             [&context](const Request& request, const Responder& respond) {
               post_execute(context, request, respond);
             });

  router.add(Method::get, "/v1/jobs/{id}/trace",
             [&context](const Request& request, const Responder& respond) {
               const auto job = find_job(context, request.params.at("id"));
               if (job->kind() != jobs::JobKind::execute) {
                 throw Error(ErrorCode::no_trace, "job " + job->id() + " is a " +
                                                      std::string(to_string(job->kind())) +
                                                      " job: only executions have traces");
               }
               api::QueryReader in(request.query);
               const auto offset = in.integer("offset").value_or(0);
               const auto limit = in.integer("limit").value_or(kMaxTracePage);
               in.finish();
               if (offset < 0 || limit < 1 || limit > kMaxTracePage) {
                 throw Error(ErrorCode::out_of_range, "offset must be >= 0 and limit in [1, " +
                                                          std::to_string(kMaxTracePage) + "]");
               }
               respond(Response::json(
                   trace_json(job->id(), job->trace_page(static_cast<std::size_t>(offset),
                                                         static_cast<std::size_t>(limit)))));
             });
}

}  // namespace porthos::routes
