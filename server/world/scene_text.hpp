#pragma once
// MoveIt's text ".scene" format, so scenes made with MoveIt load as they are:
//
//   <scene name>
//   * <object name>
//   [<x> <y> <z>                 object pose (newer MoveIt versions), then
//    <qx> <qy> <qz> <qw>]
//   <number of shapes>
//   <box|cylinder|sphere>        per shape: type,
//   <dimensions>                 box: x y z; cylinder: radius length; sphere: radius
//   <x> <y> <z>                  position
//   <qx> <qy> <qz> <qw>          orientation
//   <r> <g> <b> <a>              colour
//   .
//
// Poses are in the planning frame (the world here). Objects come out static.

#include <string>
#include <vector>

#include "world/scene_object.hpp"

namespace porthos::world {

// Objects one import (or change) brings at most: each costs a model rebuild's share and a
// collision check, and MuJoCo gives up near 2,500 bodies.
constexpr std::size_t kMaxSceneObjects = 256;

struct SceneText {
  std::string name;
  std::vector<SceneObject> objects;
};

// Throws Error 400 "malformed_scene" naming the line.
SceneText parse_scene_text(const std::string& text);

std::string write_scene_text(const std::string& name, const std::vector<SceneObject>& objects);

}  // namespace porthos::world
