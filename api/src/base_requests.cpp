#include "porthos/api/base_requests.hpp"

#include "porthos/api/error.hpp"

namespace porthos::api {

BasePlanOptions parse_base_plan_options(const Json& base) {
  ObjectReader in(base, "base");
  BasePlanOptions o;
  o.mode = in.optional_enum<BasePlanMode>("mode");
  if (const Json* start = in.optional_object("start")) {
    o.start = parse_pose2d(*start, "base.start");
  }
  if (const Json* bounds = in.optional_object("bounds")) {
    ObjectReader b(*bounds, "base.bounds");
    o.bounds =
        Bounds2DSpec{b.number("x_low"), b.number("x_high"), b.number("y_low"), b.number("y_high")};
    b.finish();
  }
  o.margin = in.optional_number("margin");
  o.max_v = in.optional_number("max_v");
  o.max_omega = in.optional_number("max_omega");
  o.reverse = in.optional_boolean("reverse");
  o.integrator = in.optional_string("integrator");
  if (o.integrator && *o.integrator != "euler" && *o.integrator != "rk4") {
    throw Error(ErrorCode::invalid_value, "base.integrator must be 'euler' or 'rk4'");
  }
  o.integration_step = in.optional_number("integration_step");
  o.propagation_step = in.optional_number("propagation_step");
  o.min_control_steps = in.optional_integer("min_control_steps");
  o.max_control_steps = in.optional_integer("max_control_steps");
  o.control_samples = in.optional_integer("control_samples");
  o.turning_radius = in.optional_number("turning_radius");
  o.connect_radius = in.optional_number("connect_radius");
  o.position_tolerance = in.optional_number("position_tolerance");
  o.yaw_tolerance = in.optional_number("yaw_tolerance");
  in.finish();
  return o;
}

BaseExecuteOptions parse_base_execute_options(const Json& base) {
  ObjectReader in(base, "base");
  BaseExecuteOptions o;
  o.position_tolerance = in.optional_number("position_tolerance");
  o.yaw_tolerance = in.optional_number("yaw_tolerance");
  o.monitor = in.optional_boolean("monitor");
  o.timeout = in.optional_number("timeout");
  in.finish();
  return o;
}

}  // namespace porthos::api
