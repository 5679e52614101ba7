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
    throw Error(ErrorCode::out_of_range, "duration must be > 0 s");
  }
  return request;
}

ArmJointsRequest parse_arm_joints(const Json& body) {
  ObjectReader in(body);
  ArmJointsRequest request;
  const Json& positions = in.object("positions");
  if (positions.empty()) throw Error(ErrorCode::empty, "positions must name at least one joint");
  for (const auto& [name, value] : positions.items()) {
    request.positions[name] = finite_number(value, "positions." + name);
  }
  request.velocity_scale = in.optional_number("velocity_scale");
  in.finish();
  if (request.velocity_scale && (*request.velocity_scale <= 0.0 || *request.velocity_scale > 1.0)) {
    throw Error(ErrorCode::out_of_range, "velocity_scale must be in (0, 1]");
  }
  return request;
}

GripperRequest parse_gripper(const Json& body) {
  ObjectReader in(body);
  GripperRequest request;
  const auto command = in.optional_string("command");
  const auto opening = in.optional_number("opening");
  request.force = in.optional_number("force");
  in.finish();
  if (command.has_value() == opening.has_value()) {
    throw Error(ErrorCode::invalid_request,
                "give exactly one of 'command' (open|close) and 'opening' (m)");
  }
  if (command) {
    if (*command == "open") {
      request.kind = GripperRequest::Kind::open;
    } else if (*command == "close") {
      request.kind = GripperRequest::Kind::close;
    } else {
      throw Error(ErrorCode::invalid_value,
                  "command must be 'open' or 'close', got '" + *command + "'");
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
  if (rtf == nullptr) throw Error(ErrorCode::missing_field, "missing required field 'rtf'");
  RateRequest request;
  if (rtf->is_string()) {
    if (rtf->get<std::string>() != "max") {
      throw Error(ErrorCode::invalid_value, "rtf must be a positive number or \"max\"");
    }
    return request;
  }
  request.rtf = finite_number(*rtf, "rtf");
  return request;
}

ControlConfigRequest parse_control_config(const Json& body) {
  ObjectReader in(body);
  ControlConfigRequest request;
  request.arm_mode = in.optional_enum<ArmMode>("arm_mode");
  request.slip_compensation = in.optional_boolean("slip_compensation");
  request.watchdog_timeout = in.optional_number("watchdog_timeout");
  request.odometry_heading = in.optional_enum<HeadingSource>("odometry_heading");
  in.finish();
  if (request.watchdog_timeout && *request.watchdog_timeout <= 0.0) {
    throw Error(ErrorCode::out_of_range, "watchdog_timeout must be > 0 s");
  }
  return request;
}

}  // namespace porthos::api
