#include "motion/base_requests.hpp"

#include <algorithm>
#include <cmath>

#include "motion/arm_requests.hpp"
#include "porthos/api/base_requests.hpp"
#include "porthos/api/error.hpp"

namespace porthos::motion {

namespace {

// Planned speeds and the timing leave the drive this much of its limits for feedback.
constexpr double kTimingShare = 0.7;

double within(std::optional<double> value, double fallback, double low, double high,
              const std::string& field) {
  const double v = value.value_or(fallback);
  if (!(v > low && v <= high)) {
    throw api::unprocessable(field + " must be in (" + std::to_string(low) + ", " +
                                 std::to_string(high) + "]",
                             "out_of_range");
  }
  return v;
}

}  // namespace

planning::BasePlanRequest base_plan_request(const api::PlanRequest& request, const api::Json& body,
                                            const sim::DriveLimits& limits) {
  if (!request.pose2d) {
    throw api::unprocessable("a base goal is a 'pose2d' {x, y, theta}", "invalid_goal");
  }
  if (request.path_constraint) {
    throw api::unprocessable("path constraints apply to the arm only", "invalid_request");
  }
  const auto o = api::parse_base_plan_options(request.base_options);
  planning::BasePlanRequest r;
  r.goal = {request.pose2d->x, request.pose2d->y, request.pose2d->theta};
  r.planner = request.planner;
  r.params = request.params;
  if (body.contains("timeout")) r.timeout = request.timeout;
  r.seed = request.seed;
  if (o.mode == "dubins") r.mode = planning::BasePlanRequest::Mode::dubins;
  if (o.mode == "reeds_shepp") {
    r.mode = planning::BasePlanRequest::Mode::reeds_shepp;
    r.reverse = true;
  }
  if (o.start) r.start = planning::Pose2D{o.start->x, o.start->y, o.start->theta};
  if (o.bounds) {
    r.bounds = planning::Bounds2D{o.bounds->x_low, o.bounds->x_high, o.bounds->y_low,
                                  o.bounds->y_high};
  }
  r.margin = o.margin.value_or(r.margin);
  r.max_v = within(o.max_v, limits.max_v, 0.0, limits.max_v, "base.max_v");
  r.max_omega = within(o.max_omega, std::min(r.max_omega, limits.max_omega), 0.0, limits.max_omega,
                       "base.max_omega");
  r.reverse = o.reverse.value_or(r.reverse);
  r.rk4 = o.integrator == "rk4";
  r.integration_step = o.integration_step.value_or(r.integration_step);
  r.propagation_step = o.propagation_step.value_or(r.propagation_step);
  if (o.min_control_steps) r.min_control_steps = static_cast<unsigned>(std::max<std::int64_t>(0, *o.min_control_steps));
  if (o.max_control_steps) {
    if (*o.max_control_steps > 10000) {
      throw api::unprocessable("base.max_control_steps must be <= 10000", "out_of_range");
    }
    r.max_control_steps = static_cast<unsigned>(std::max<std::int64_t>(0, *o.max_control_steps));
  }
  if (o.control_samples) {
    r.control_samples = static_cast<unsigned>(std::clamp<std::int64_t>(*o.control_samples, 0, 100000));
  }
  r.turning_radius = o.turning_radius.value_or(r.turning_radius);
  r.connect_radius = o.connect_radius.value_or(r.connect_radius);
  r.position_tolerance = o.position_tolerance.value_or(r.position_tolerance);
  r.yaw_tolerance = o.yaw_tolerance.value_or(r.yaw_tolerance);
  const auto collision = body.contains("collision") ? request.collision : api::CollisionSpec{"objects", 0.02};
  r.collision.objects = collision.sources != "octomap";
  r.collision.octomap = collision.sources != "objects";
  r.collision.padding = collision.padding;
  r.limits.max_v = r.max_v;
  r.limits.max_omega = r.max_omega;
  r.limits.max_accel = kTimingShare * limits.max_accel;
  r.limits.max_alpha = kTimingShare * limits.max_alpha;
  return r;
}

nlohmann::json pose_json(const planning::Pose2D& pose) {
  return {{"x", pose.x}, {"y", pose.y}, {"theta", pose.theta}};
}

nlohmann::json base_plan_result_json(const planning::BasePlanResult& r) {
  nlohmann::json path = nlohmann::json::array();
  for (const auto& p : r.path) path.push_back(pose_json(p));
  nlohmann::json controls = nlohmann::json::array();
  for (const auto& c : r.controls) {
    controls.push_back({{"v", c.twist.v}, {"omega", c.twist.omega}, {"duration", c.duration}});
  }
  nlohmann::json points = nlohmann::json::array();
  const auto& t = r.trajectory;
  for (std::size_t k = 0; k < t.time.size(); ++k) {
    points.push_back({{"t", t.time[k]},
                      {"x", t.poses[k].x},
                      {"y", t.poses[k].y},
                      {"theta", t.poses[k].theta},
                      {"v", t.twists[k].v},
                      {"omega", t.twists[k].omega}});
  }
  return {{"planner", r.planner},
          {"mode", r.mode},
          {"planning_time", r.planning_time},
          {"simplify_time", r.simplify_time},
          {"states_sampled", r.states_sampled},
          {"validity_checks", r.validity_checks},
          {"path", path},
          {"controls", controls},
          {"path_states", r.path_states},
          {"connected", r.connected},
          {"path_length", r.path_length},
          {"path_duration", r.path_duration},
          {"goal", pose_json(r.goal)},
          {"goal_position_error", r.goal_position_error},
          {"goal_yaw_error", r.goal_yaw_error},
          {"bounds",
           {{"x_low", r.bounds.x_low},
            {"x_high", r.bounds.x_high},
            {"y_low", r.bounds.y_low},
            {"y_high", r.bounds.y_high}}},
          {"trajectory", {{"duration", t.duration()}, {"points", points}}}};
}

BaseExecutionRequest base_execution_request(const api::ExecuteRequest& request,
                                            const planning::BasePlanResult& plan,
                                            const sim::DriveLimits& limits) {
  const auto o = api::parse_base_execute_options(request.base_options);
  BaseExecutionRequest out;
  out.monitor = o.monitor.value_or(true);
  BaseExecutionSettings& s = out.settings;
  const std::string controller = request.controller.empty() ? "smooth" : request.controller;
  if (controller == "waypoint") {
    s.controller = BaseExecutionSettings::Controller::waypoint;
  } else if (controller != "smooth") {
    throw api::unprocessable("unknown controller '" + controller + "' (smooth, waypoint)",
                             "unknown_controller");
  }
  s.goal = plan.goal;
  s.position_tolerance = within(o.position_tolerance, s.position_tolerance, 0.0, 0.5,
                                "base.position_tolerance");
  s.yaw_tolerance = within(o.yaw_tolerance, s.yaw_tolerance, 0.0, 0.5, "base.yaw_tolerance");
  s.max_v = limits.max_v;
  s.max_omega = limits.max_omega;
  // Generous by default: the waypoint controller stops and turns at every state.
  const double expected = plan.trajectory.duration() + 3.0 * plan.path.size() + 30.0;
  s.timeout = within(o.timeout, expected, 0.0, 3600.0, "base.timeout");
  return out;
}

}  // namespace porthos::motion
