#pragma once
// Requests of the task endpoints: POST /v1/tasks/pick and /v1/tasks/place.

#include <array>
#include <optional>
#include <string>

#include "porthos/api/json_input.hpp"

namespace porthos::api {

// Where the tool centre point (between the pads) should be when the fingers close, world frame;
// the fingers point along the orientation's y axis and close along its x axis.
struct GraspPose {
  std::array<double, 3> position{};
  std::array<double, 4> orientation{0, 0, 0, 1};  // x y z w, normalised
};

struct PickTaskRequest {
  std::string object;
  std::optional<GraspPose> grasp;  // default: generated for the object's shape
  double force = 3.0;              // N per finger (checked as a gripper command's)
  double timeout = 60.0;           // s of simulated time, (0, 600]
  bool wait = false;
};
PickTaskRequest parse_pick_task(const Json& body);

struct PlaceTaskRequest {
  std::string object;
  std::array<double, 3> position{};  // the object's centre, world frame (the only frame)
  double timeout = 60.0;
  bool wait = false;
};
PlaceTaskRequest parse_place_task(const Json& body);

}  // namespace porthos::api
