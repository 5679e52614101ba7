#pragma once
// Planning arm motions: a joint or gripper-pose goal, OMPL's geometric planners over the group's
// joint space with FCL collision checking, optional orientation path constraint, then path
// simplification and time parameterisation.
//
// Two phases, so a bad request fails before any planning time is spent:
//   prepare_arm_plan() validates (planner, limits, start and goal collisions, IK reachability)
//   and throws PlanRequestError; solve_arm_plan() plans and returns the result.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Geometry>

#include "porthos/planning/collision_checker.hpp"
#include "porthos/planning/plan_request_error.hpp"
#include "porthos/planning/planners.hpp"
#include "porthos/planning/planning_scene.hpp"
#include "porthos/planning/trajectory.hpp"

namespace porthos::planning {

// How a planned path is simplified: full is OMPL's simplification steps (vertex reduction,
// shortcuts, better goals, B-spline smoothing), each once in the joint space and repeated to a
// fixed point (OMPL's simplify) on the constraint manifold; shortcut is vertex reduction and
// shortcuts only.
enum class SimplifyMode { full, shortcut, none };

struct JointGoal {
  std::vector<double> positions;  // in the group's joint order
};

struct PoseGoal {
  Isometry target;                      // the end effector's pose in the robot's root frame
  double position_tolerance = 1e-3;     // m
  double orientation_tolerance = 0.01;  // rad
  bool orientation = true;
};

// A straight-line motion of the end effector through `waypoints` (as MoveIt's
// computeCartesianPath): positions interpolated linearly and orientations by slerp, one IK solution
// every `step` m (or kCartesianAngleStep rad of turn), each seeded by the one before. The path
// ends early where IK fails, a joint would jump more than `max_joint_jump`, or (with
// `avoid_collisions`) a state collides; ArmPlanResult::fraction says how much was achieved, and
// the plan succeeds when that is at least `min_fraction`.
struct CartesianGoal {
  std::vector<Isometry> waypoints;  // end effector poses in the robot's root frame
  double step = 0.005;              // m
  double max_joint_jump = 0.2;      // rad between consecutive solutions, any joint
  // false: no collision checks at all, the start's included (e.g. lifting an object off the
  // table it stands on, or moving the open fingers around it).
  bool avoid_collisions = true;
  double min_fraction = 1.0;  // (0, 1]
};
constexpr double kCartesianAngleStep = 0.02;  // rad

// Keep the end effector's orientation within `tolerance` (rad, about each axis of the target
// frame) of `orientation` (world frame) along the whole path.
struct OrientationConstraint {
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d tolerance = Eigen::Vector3d::Constant(0.1);
};

struct ArmPlanRequest {
  std::string group = "arm";
  std::variant<JointGoal, PoseGoal, CartesianGoal> goal;
  std::string planner = "RRTConnect";
  PlannerParams params;
  double timeout = 5.0;               // s of planning
  std::optional<std::uint64_t> seed;  // reproducible runs
  CollisionOptions collision;         // sources and padding (moving joints are the group's)
  std::optional<OrientationConstraint> path_constraint;
  double velocity_scale = 1.0;
  double acceleration_scale = 1.0;
  // Corner blending follows any of them.
  SimplifyMode simplify = SimplifyMode::full;
  double simplify_timeout = 0.5;  // s
  // The planner checks motions every `resolution` x the joint space's extent (7.6 rad for the
  // arm), with the robot padded by collision.padding + swept_spacing / 2; the final path is then
  // re-checked wherever any point of the robot has moved `swept_spacing` (a bound on the links'
  // travel, see swept_path.hpp), so it keeps collision.padding at every point, or is refused.
  double resolution = 0.01;
  double swept_spacing = 0.004;  // m
  int goal_samples = 4;          // IK solutions offered to the planner for a pose goal
};

struct ArmPlanResult {
  bool success = false;
  std::string error;
  std::string planner;
  double planning_time = 0.0;  // s
  double simplify_time = 0.0;  // s
  std::size_t states_sampled = 0;
  // Configurations evaluated (checked, or proved free by free_travel); answers the planner had
  // already (its validity memo) are not counted again.
  std::size_t validity_checks = 0;
  std::vector<int> variables;  // the group's variables
  std::vector<std::string> joint_names;
  std::vector<std::vector<double>> path;  // waypoints, group order
  Trajectory trajectory;
  double path_length = 0.0;     // joint space (rad)
  double ee_path_length = 0.0;  // m, the end effector's origin
  // m, the end effector's origin at each sample of the timed path, in the world (for viewers).
  std::vector<Eigen::Vector3d> ee_path;
  bool valid = false;  // the path keeps the padding at every point (and the constraint)
  // m: the smallest distance from the robot (and what it holds) to the world along the path, at
  // sampled points; infinite with nothing to collide with.
  double min_clearance = 0.0;
  double max_orientation_deviation = 0.0;  // rad, when path constrained
  // A failed plan: the start's and the (first) goal's unpadded clearance and closest pair.
  std::optional<Clearance> start_clearance;
  std::optional<Clearance> goal_clearance;
  // Cartesian paths: the share of the path's steps achieved (turning steps count too), and the
  // end effector's largest distance from the straight lines at the timed samples (m).
  double fraction = 1.0;
  double max_line_deviation = 0.0;
  // What the path was checked against: the request's sources, padding and moving variables
  // (execution re-checks the path against the world as it is then).
  CollisionOptions collision;
};

struct ArmPlanProblem;  // opaque: the validated problem
using ArmPlanProblemPtr = std::shared_ptr<const ArmPlanProblem>;

ArmPlanProblemPtr prepare_arm_plan(const PlanningScenePtr& scene, const ArmPlanRequest& request);

// `cancelled` is polled while planning; returning true stops the planner.
ArmPlanResult solve_arm_plan(const ArmPlanProblemPtr& problem,
                             const std::function<bool()>& cancelled = {});

// Convenience: both phases.
ArmPlanResult plan_arm(const PlanningScenePtr& scene, const ArmPlanRequest& request,
                       const std::function<bool()>& cancelled = {});

}  // namespace porthos::planning
