#pragma once
// The `base` options of POST /v1/plan (group base) and POST /v1/execute (base plans). Structure
// is checked here (400s); every field is optional and defaults in the server.

#include <optional>
#include <string>

#include "porthos/api/json_input.hpp"
#include "porthos/api/planning_requests.hpp"

namespace porthos::api {

struct Bounds2DSpec {
  double x_low = 0.0, x_high = 0.0, y_low = 0.0, y_high = 0.0;
};

struct BasePlanOptions {
  std::optional<BasePlanMode> mode;
  std::optional<Pose2DSpec> start;  // default: where the base stands
  std::optional<Bounds2DSpec> bounds;
  std::optional<double> margin;
  std::optional<double> max_v;
  std::optional<double> max_omega;
  std::optional<bool> reverse;
  std::optional<std::string> integrator;  // euler | rk4
  std::optional<double> integration_step;
  std::optional<double> propagation_step;
  std::optional<std::int64_t> min_control_steps;
  std::optional<std::int64_t> max_control_steps;
  std::optional<std::int64_t> control_samples;
  std::optional<double> turning_radius;
  std::optional<double> connect_radius;
  std::optional<double> position_tolerance;
  std::optional<double> yaw_tolerance;
};
BasePlanOptions parse_base_plan_options(const Json& base);

struct BaseExecuteOptions {
  std::optional<double> position_tolerance;  // m, final pose
  std::optional<double> yaw_tolerance;       // rad
  std::optional<bool> monitor;               // stop when the path becomes blocked
  std::optional<double> timeout;             // s of simulated time
};
BaseExecuteOptions parse_base_execute_options(const Json& base);

}  // namespace porthos::api
