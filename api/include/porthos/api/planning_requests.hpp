#pragma once
// Requests of the planning endpoints: /v1/plan, /v1/ik, /v1/collision/check, /v1/execute.
// Structure is checked here (400s); names, limits and reachability by the server (422s).

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "porthos/api/json_input.hpp"

namespace porthos::api {

struct PoseSpec {
  std::array<double, 3> position{};
  std::array<double, 4> orientation{0, 0, 0, 1};  // x y z w, normalised by the parser
  Frame frame = Frame::base;
  double position_tolerance = 1e-3;
  double orientation_tolerance = 0.01;
  bool orientation_given = true;  // false: position only
};

struct CollisionSpec {
  CollisionSources sources = CollisionSources::both;
  double padding = 0.01;  // m around the robot's links
};

struct OrientationConstraintSpec {
  std::array<double, 4> orientation{0, 0, 0, 1};
  Frame frame = Frame::base;
  std::array<double, 3> tolerance{0.1, 0.1, 0.1};  // rad about the target's axes
};

struct Pose2DSpec {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

// A straight-line arm motion through waypoints (planning::CartesianGoal).
struct CartesianWaypoint {
  std::array<double, 3> position{};
  std::optional<std::array<double, 4>> orientation;  // x y z w; empty: the previous waypoint's
};
enum class CartesianFrame {
  world,
  base,
  tool,  // offsets from the gripper's pose at the start, in its own axes (link7)
};
struct CartesianSpec {
  std::vector<CartesianWaypoint> waypoints;
  CartesianFrame frame = CartesianFrame::base;
  double step = 0.005;          // m
  double max_joint_jump = 0.2;  // rad
  bool avoid_collisions = true;
  double min_fraction = 1.0;
};

// POST /v1/plan
struct PlanRequest {
  MotionGroup group = MotionGroup::arm;
  std::optional<std::map<std::string, double>> joints;  // arm goal: joint targets
  std::optional<PoseSpec> pose;                         // arm goal: gripper pose
  std::optional<Pose2DSpec> pose2d;                     // base goal (issue 5)
  std::optional<CartesianSpec> cartesian;               // arm: instead of a goal
  std::string planner;                                  // default depends on the group
  std::map<std::string, std::string> params;
  double timeout = 5.0;
  std::optional<std::uint64_t> seed;
  bool wait = false;
  CollisionSpec collision;
  std::optional<OrientationConstraintSpec> path_constraint;
  double velocity_scale = 1.0;
  double acceleration_scale = 1.0;
  double simplify_timeout = 0.5;
  Json base_options = Json::object();  // base planning options (base_requests.hpp)
};
PlanRequest parse_plan(const Json& body);

// POST /v1/ik
struct IkRequestSpec {
  std::string group = "arm";
  PoseSpec pose;
  std::optional<CollisionSpec> collision;  // default: both sources; {"check": false} disables
  bool check_collisions = true;
  int max_solutions = 1;
  double timeout = 2.0;  // s, a guard: the attempt budget decides the answer, never the load
  std::optional<std::uint64_t> seed;
};
IkRequestSpec parse_ik(const Json& body);

// POST /v1/collision/check
struct CollisionCheckRequest {
  std::map<std::string, double> joints;  // others at their current values
  CollisionSpec collision;
  int max_contacts = 16;
};
CollisionCheckRequest parse_collision_check(const Json& body);

// POST /v1/execute
struct TrajectorySpec {
  std::vector<std::string> joint_names;
  std::vector<double> time;
  std::vector<std::vector<double>> positions;
  std::vector<std::vector<double>> velocities;  // empty: estimated
};
struct ExecuteRequest {
  std::optional<std::string> plan;           // a plan job id
  std::optional<TrajectorySpec> trajectory;  // or an explicit arm trajectory
  std::optional<MotionGroup> group;          // when given, the plan must be of this group
  std::optional<BaseController> controller;  // base executions
  bool wait = false;
  Json base_options = Json::object();
};
ExecuteRequest parse_execute(const Json& body);

// Shared pieces.
PoseSpec parse_pose(const Json& value, const std::string& field);
// {x, y, theta}: theta within a turn (radians), x and y within kMaxPlaneCoordinate.
Pose2DSpec parse_pose2d(const Json& value, const std::string& field);
constexpr double kMaxPlaneCoordinate = 1000.0;  // m
CollisionSpec parse_collision(const Json& value, const std::string& field);

}  // namespace porthos::api
