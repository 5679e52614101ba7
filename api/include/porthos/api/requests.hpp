#pragma once
// Request bodies of the /v1 API as C++ types. parse_* check structure (types, finiteness, unknown
// fields; 400). Limits that depend on the robot (422) are checked by the server, which knows them.

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "porthos/api/json_input.hpp"

namespace porthos::api {

// POST /v1/base/velocity
struct BaseVelocityRequest {
  double v = 0.0;                  // m/s, forward
  double omega = 0.0;              // rad/s, counter-clockwise
  std::optional<double> duration;  // s of simulated time; without it the watchdog applies
};
BaseVelocityRequest parse_base_velocity(const Json& body);

// POST /v1/arm/joints
struct ArmJointsRequest {
  std::map<std::string, double> positions;  // joint name -> hold target (rad or m)
  std::optional<double> velocity_scale;     // fraction of each joint's velocity limit, (0, 1]
};
ArmJointsRequest parse_arm_joints(const Json& body);

// POST /v1/gripper: {"command":"open"|"close"} or {"opening": metres between the fingers}
struct GripperRequest {
  enum class Kind { open, close, opening } kind = Kind::open;
  double opening = 0.0;
  std::optional<double> force;  // N per finger once in contact
};
GripperRequest parse_gripper(const Json& body);

// POST /v1/sim/step
struct StepRequest {
  std::int64_t steps = 1;
};
StepRequest parse_step(const Json& body);

// POST /v1/sim/reset
struct ResetRequest {
  std::optional<std::string> keyframe;  // default: "home" if the scene has it
};
ResetRequest parse_reset(const Json& body);

// PUT /v1/sim/rate: {"rtf": 2.5} or {"rtf": "max"}
struct RateRequest {
  std::optional<double> rtf;  // empty means as fast as possible
};
RateRequest parse_rate(const Json& body);

// PUT /v1/control
struct ControlConfigRequest {
  std::optional<ArmMode> arm_mode;
  std::optional<bool> slip_compensation;
  std::optional<double> watchdog_timeout;  // s of simulated time
  std::optional<HeadingSource> odometry_heading;
};
ControlConfigRequest parse_control_config(const Json& body);

}  // namespace porthos::api
