#include "porthos/api/requests.hpp"

#include "porthos/api/error.hpp"

namespace porthos::api {

BaseVelocityRequest parse_base_velocity(const Json& body) {
  ObjectReader in(body);
  BaseVelocityRequest request;
  request.v = in.number("v");
  request.omega = in.number("omega");
  request.duration = in.optional_number("duration");
  in.finish();
  if (request.duration && *request.duration <= 0.0) {
    throw unprocessable("duration must be > 0 s", "out_of_range");
  }
  return request;
}

ArmJointsRequest parse_arm_joints(const Json& body) {
  ObjectReader in(body);
  ArmJointsRequest request;
  const Json& positions = in.object("positions");
  if (positions.empty()) throw unprocessable("positions must name at least one joint", "empty");
  for (const auto& [name, value] : positions.items()) {
    request.positions[name] = finite_number(value, "positions." + name);
  }
  request.velocity_scale = in.optional_number("velocity_scale");
  in.finish();
  if (request.velocity_scale && (*request.velocity_scale <= 0.0 || *request.velocity_scale > 1.0)) {
    throw unprocessable("velocity_scale must be in (0, 1]", "out_of_range");
  }
  return request;
}

GripperRequest parse_gripper(const Json& body) {
  ObjectReader in(body);
  GripperRequest request;
  const auto command = in.optional_string("command");
  const auto opening = in.optional_number("opening");
  in.finish();
  if (command.has_value() == opening.has_value()) {
    throw bad_request("give exactly one of 'command' (open|close) and 'opening' (m)",
                      "invalid_request");
  }
  if (command) {
    if (*command == "open") {
      request.kind = GripperRequest::Kind::open;
    } else if (*command == "close") {
      request.kind = GripperRequest::Kind::close;
    } else {
      throw unprocessable("command must be 'open' or 'close', got '" + *command + "'",
                          "invalid_value");
    }
  } else {
    request.kind = GripperRequest::Kind::opening;
    request.opening = *opening;
  }
  return request;
}

StepRequest parse_step(const Json& body) {
  ObjectReader in(body);
  StepRequest request;
  request.steps = in.optional_integer("steps").value_or(1);
  in.finish();
  return request;
}

ResetRequest parse_reset(const Json& body) {
  ObjectReader in(body);
  ResetRequest request;
  request.keyframe = in.optional_string("keyframe");
  in.finish();
  return request;
}

RateRequest parse_rate(const Json& body) {
  ObjectReader in(body);
  const Json* rtf = in.optional_value("rtf");
  in.finish();
  if (rtf == nullptr) throw bad_request("missing required field 'rtf'", "missing_field");
  RateRequest request;
  if (rtf->is_string()) {
    if (rtf->get<std::string>() != "max") {
      throw unprocessable("rtf must be a positive number or \"max\"", "invalid_value");
    }
    return request;
  }
  request.rtf = finite_number(*rtf, "rtf");
  return request;
}

ControlConfigRequest parse_control_config(const Json& body) {
  ObjectReader in(body);
  ControlConfigRequest request;
  request.arm_mode = in.optional_string("arm_mode");
  request.slip_compensation = in.optional_boolean("slip_compensation");
  request.watchdog_timeout = in.optional_number("watchdog_timeout");
  request.odometry_heading = in.optional_string("odometry_heading");
  in.finish();
  if (request.arm_mode && *request.arm_mode != "feedforward" && *request.arm_mode != "thesis") {
    throw unprocessable("arm_mode must be 'feedforward' or 'thesis'", "invalid_value");
  }
  if (request.odometry_heading && *request.odometry_heading != "gyro" &&
      *request.odometry_heading != "wheels") {
    throw unprocessable("odometry_heading must be 'gyro' or 'wheels'", "invalid_value");
  }
  if (request.watchdog_timeout && *request.watchdog_timeout <= 0.0) {
    throw unprocessable("watchdog_timeout must be > 0 s", "out_of_range");
  }
  return request;
}

}  // namespace porthos::api
