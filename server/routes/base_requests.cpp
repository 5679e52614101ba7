#include "routes/base_requests.hpp"

#include <algorithm>
#include <cmath>

#include "motion/base_defaults.hpp"
#include "porthos/api/base_requests.hpp"
#include "porthos/api/error.hpp"
#include "routes/arm_requests.hpp"

namespace porthos::routes {

namespace {

double within(std::optional<double> value, double fallback, double low, double high,
              const std::string& field) {
  const double v = value.value_or(fallback);
  if (!(v > low && v <= high)) {
    throw Error(ErrorCode::out_of_range,
                field + " must be in (" + std::to_string(low) + ", " + std::to_string(high) + "]");
  }
  return v;
}

}  // namespace

planning::BasePlanRequest base_plan_request(const api::PlanRequest& request, const api::Json& body,
                                            const model::DriveLimits& limits) {
  if (!request.pose2d) {
    throw Error(ErrorCode::invalid_goal, "a base goal is a 'pose2d' {x, y, theta}");
  }
  if (request.path_constraint) {
    throw Error(ErrorCode::wrong_group, "path constraints apply to the arm only");
  }
  const auto o = api::parse_base_plan_options(request.base_options);
  planning::BasePlanRequest r = motion::default_base_plan(
      {request.pose2d->x, request.pose2d->y, request.pose2d->theta}, limits);
  r.planner = request.planner;
  r.params = request.params;
  if (body.contains("timeout")) r.timeout = request.timeout;
  r.seed = request.seed;
  if (o.mode == BasePlanMode::dubins) r.mode = planning::BasePlanRequest::Mode::dubins;
  if (o.mode == BasePlanMode::reeds_shepp) {
    r.mode = planning::BasePlanRequest::Mode::reeds_shepp;
    r.reverse = true;
  }
  if (o.start) r.start = planning::Pose2D{o.start->x, o.start->y, o.start->theta};
  if (o.bounds) {
    r.bounds =
        planning::Bounds2D{o.bounds->x_low, o.bounds->x_high, o.bounds->y_low, o.bounds->y_high};
  }
  r.margin = o.margin.value_or(r.margin);
  r.max_v = within(o.max_v, limits.max_v, 0.0, limits.max_v, "base.max_v");
  r.max_omega = within(o.max_omega, std::min(r.max_omega, limits.max_omega), 0.0, limits.max_omega,
                       "base.max_omega");
  r.reverse = o.reverse.value_or(r.reverse);
  r.rk4 = o.integrator == "rk4";
  r.integration_step = o.integration_step.value_or(r.integration_step);
  r.propagation_step = o.propagation_step.value_or(r.propagation_step);
  if (o.min_control_steps)
    r.min_control_steps = static_cast<unsigned>(std::max<std::int64_t>(0, *o.min_control_steps));
  if (o.max_control_steps) {
    if (*o.max_control_steps > 10000) {
      throw Error(ErrorCode::out_of_range, "base.max_control_steps must be <= 10000");
    }
    r.max_control_steps = static_cast<unsigned>(std::max<std::int64_t>(0, *o.max_control_steps));
  }
  if (o.control_samples) {
    r.control_samples =
        static_cast<unsigned>(std::clamp<std::int64_t>(*o.control_samples, 0, 100000));
  }
  r.turning_radius = o.turning_radius.value_or(r.turning_radius);
  r.connect_radius = o.connect_radius.value_or(r.connect_radius);
  r.position_tolerance = o.position_tolerance.value_or(r.position_tolerance);
  r.yaw_tolerance = o.yaw_tolerance.value_or(r.yaw_tolerance);
  const auto collision = body.contains("collision")
                             ? request.collision
                             : api::CollisionSpec{CollisionSources::objects, 0.02};
  r.collision.objects = collision.sources != CollisionSources::octomap;
  r.collision.octomap = collision.sources != CollisionSources::objects;
  r.collision.padding = collision.padding;
  r.limits.max_v = r.max_v;
  r.limits.max_omega = r.max_omega;
  return r;
}

motion::BaseExecutionRequest base_execution_request(
    const api::ExecuteRequest& request, std::shared_ptr<const planning::BasePlanResult> plan_ptr,
    const model::DriveLimits& limits) {
  const auto o = api::parse_base_execute_options(request.base_options);
  motion::BaseExecutionRequest out = motion::default_base_execution(std::move(plan_ptr), limits);
  out.monitor = o.monitor.value_or(true);
  execution::BaseExecutionSettings& s = out.settings;
  s.controller = request.controller.value_or(BaseController::smooth);
  // The waypoint controller (the thesis's) stops within 3 cm of the path's last state.
  const bool waypoint = s.controller == BaseController::waypoint;
  s.position_tolerance = within(o.position_tolerance, waypoint ? 0.05 : s.position_tolerance, 0.0,
                                0.5, "base.position_tolerance");
  s.yaw_tolerance =
      within(o.yaw_tolerance, waypoint ? 0.01 : s.yaw_tolerance, 0.0, 0.5, "base.yaw_tolerance");
  // Generous by default: the waypoint controller stops and turns at every state.
  s.timeout = within(o.timeout, s.timeout, 0.0, 3600.0, "base.timeout");
  return out;
}

}  // namespace porthos::routes
