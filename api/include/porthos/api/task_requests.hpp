#pragma once
// Requests of the task endpoints: POST /v1/tasks/pick and /v1/tasks/place.

#include <array>
#include <string>

#include "porthos/api/json_input.hpp"

namespace porthos::api {

struct PickTaskRequest {
  std::string object;
  double force = 3.0;     // N per finger (checked as a gripper command's)
  double timeout = 60.0;  // s of simulated time, (0, 600]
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
