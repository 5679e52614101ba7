#pragma once
// The enumerations that cross layers (the API parses them from their names once; the core uses
// the values), each with its one string form. to_string() and parse_name() work for every enum
// that has an EnumNames specialisation below.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace porthos {

// What a plan or an execution moves.
enum class MotionGroup { arm, base, whole_body };
// The arm's joint control: thesis PIDs with inverse-dynamics feedforward, or the PIDs alone.
enum class ArmMode { feedforward, thesis };
// Where the wheel odometry takes its heading from.
enum class HeadingSource { gyro, wheels };
// How a base plan is executed (see server/execution/base_execution.hpp).
enum class BaseController { smooth, waypoint };
// How a base plan is planned (see planning/base_planner.hpp).
enum class BasePlanMode { control, dubins, reeds_shepp };
// What collision checks look at.
enum class CollisionSources { objects, octomap, both };
// The frame a pose is given in: the world, or the robot's base_link.
enum class Frame { world, base };

template <class E>
struct EnumNames;  // static constexpr std::array<std::pair<E, std::string_view>, N> values

template <>
struct EnumNames<MotionGroup> {
  static constexpr std::array values = {
      std::pair{MotionGroup::arm, std::string_view("arm")},
      std::pair{MotionGroup::base, std::string_view("base")},
      std::pair{MotionGroup::whole_body, std::string_view("whole_body")}};
};
template <>
struct EnumNames<ArmMode> {
  static constexpr std::array values = {
      std::pair{ArmMode::feedforward, std::string_view("feedforward")},
      std::pair{ArmMode::thesis, std::string_view("thesis")}};
};
template <>
struct EnumNames<HeadingSource> {
  static constexpr std::array values = {
      std::pair{HeadingSource::gyro, std::string_view("gyro")},
      std::pair{HeadingSource::wheels, std::string_view("wheels")}};
};
template <>
struct EnumNames<BaseController> {
  static constexpr std::array values = {
      std::pair{BaseController::smooth, std::string_view("smooth")},
      std::pair{BaseController::waypoint, std::string_view("waypoint")}};
};
template <>
struct EnumNames<BasePlanMode> {
  static constexpr std::array values = {
      std::pair{BasePlanMode::control, std::string_view("control")},
      std::pair{BasePlanMode::dubins, std::string_view("dubins")},
      std::pair{BasePlanMode::reeds_shepp, std::string_view("reeds_shepp")}};
};
template <>
struct EnumNames<CollisionSources> {
  static constexpr std::array values = {
      std::pair{CollisionSources::objects, std::string_view("objects")},
      std::pair{CollisionSources::octomap, std::string_view("octomap")},
      std::pair{CollisionSources::both, std::string_view("both")}};
};
template <>
struct EnumNames<Frame> {
  static constexpr std::array values = {std::pair{Frame::world, std::string_view("world")},
                                        std::pair{Frame::base, std::string_view("base")}};
};

template <class E>
constexpr std::string_view to_string(E value) requires requires {
  EnumNames<E>::values;
}
{
  for (const auto& [v, name] : EnumNames<E>::values) {
    if (v == value) return name;
  }
  return "?";
}

template <class E>
std::optional<E> parse_name(std::string_view text) {
  for (const auto& [v, name] : EnumNames<E>::values) {
    if (name == text) return v;
  }
  return std::nullopt;
}

// "'a', 'b' or 'c'", for messages that list the valid names.
template <class E>
std::string name_choices() {
  std::string out;
  const auto& values = EnumNames<E>::values;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += i + 1 == values.size() ? " or " : ", ";
    out += "'" + std::string(values[i].second) + "'";
  }
  return out;
}

}  // namespace porthos
