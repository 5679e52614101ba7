#pragma once
// Requests of the planning-scene endpoints: /v1/scene/objects, /v1/scene/attach, /v1/scene/detach.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "porthos/api/json_input.hpp"

namespace porthos::api {

struct ShapeSpec {
  std::string type;                               // box | cylinder | sphere
  std::array<double, 3> size{};                   // box: full lengths x y z
  double radius = 0.0;                            // cylinder, sphere
  double length = 0.0;                            // cylinder, along its z axis
  std::array<double, 3> position{0, 0, 0};        // in the object's frame
  std::array<double, 4> orientation{0, 0, 0, 1};  // x y z w
  std::optional<std::array<double, 4>> rgba;
};

// POST /v1/scene/objects
struct ObjectRequest {
  std::string name;
  std::vector<ShapeSpec> shapes;
  std::array<double, 3> position{0, 0, 0};
  std::array<double, 4> orientation{0, 0, 0, 1};  // x y z w
  Frame frame = Frame::world;
  bool dynamic = false;
  double mass = 0.1;
  std::optional<std::array<double, 4>> rgba;
};
ObjectRequest parse_object_request(const Json& body);

// POST /v1/scene/attach
struct AttachRequest {
  std::string object;
  std::string link = "link7";
  std::optional<std::vector<std::string>> touch_links;
};
AttachRequest parse_attach(const Json& body);

// POST /v1/scene/detach
std::string parse_detach(const Json& body);

// Names of objects: letters, digits, '_' and '-', at most 64.
void check_object_name(const std::string& name);

}  // namespace porthos::api
