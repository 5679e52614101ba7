#pragma once
// Objects added to the world at run time (POST /v1/scene/objects, .scene imports): primitive
// shapes at a pose, static or free to move, possibly held by the gripper.

#include <array>
#include <string>
#include <vector>

namespace porthos::world {

struct ObjectShape {
  enum class Type { box, cylinder, sphere };
  Type type = Type::box;
  // MuJoCo sizes: box half extents; cylinder (radius, half-height); sphere (radius).
  std::array<double, 3> size{0.05, 0.05, 0.05};
  std::array<double, 3> position{0, 0, 0};       // in the object's frame
  std::array<double, 4> quaternion{1, 0, 0, 0};  // w x y z (MuJoCo order)
  std::array<double, 4> rgba{0.3, 0.6, 0.9, 1.0};
};

struct SceneObject {
  std::string name;
  std::vector<ObjectShape> shapes;
  std::array<double, 3> position{0, 0, 0};       // world
  std::array<double, 4> quaternion{1, 0, 0, 0};  // w x y z
  bool dynamic = false;                          // a free body (can be pushed, grasped)
  double mass = 0.1;                             // kg, dynamic objects
};

// An object held by a robot link: it moves rigidly with it.
struct Attachment {
  std::string object;  // a body of the scene or a SceneObject
  std::string link = "link7";
  std::array<double, 3> position{0, 0, 0};  // in the link's frame
  std::array<double, 4> quaternion{1, 0, 0, 0};
  std::vector<std::string> touch_links;  // links it may touch (the fingers)
};

}  // namespace porthos::world
