#pragma once
// Planning the base and the arm together (group "whole_body"): one path in SE(2) x R^7, planned
// by OMPL's geometric planners, checked with the base and the arm where each state puts them,
// and timed as one trajectory whose base part the drive follows and whose arm part the arm's
// controllers follow, on the same clock.
//
// The base's steering between two states is turn in place, drive straight (forwards or
// backwards, whichever turns less), turn in place, with the arm moving along in proportion: the
// skid-steer P3-AT can follow it exactly (it turns on the spot, so Dubins or Reeds-Shepp curves'
// minimum radius would only lengthen its paths), and its length (metres driven + turn_weight x
// radians turned) is what the motion costs.
//
// Two phases, like the arm planner: prepare_whole_body_plan() refuses a bad request
// (PlanRequestError) before any planning time is spent; solve_whole_body_plan() plans.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "porthos/planning/base_collision.hpp"
#include "porthos/planning/base_planner.hpp"
#include "porthos/planning/collision_checker.hpp"
#include "porthos/planning/plan_request_error.hpp"
#include "porthos/planning/planners.hpp"
#include "porthos/planning/planning_scene.hpp"
#include "porthos/planning/trajectory.hpp"

namespace porthos::planning {

// A whole-body configuration: where the root link stands and the arm's joints (group order).
struct WholeBodyConfiguration {
  Pose2D base;
  std::vector<double> arm;
};

// The gripper at a pose in the world, the base wherever it serves best: the robot's own pose
// when the arm reaches it from there, else the nearest base placement (base_placement.hpp)
// from which it does, collision-free.
struct WholeBodyPoseGoal {
  Isometry target;  // the end effector in the world
  double position_tolerance = 1e-3;
  double orientation_tolerance = 0.01;
  bool orientation = true;
};

struct WholeBodyPlanRequest {
  std::variant<WholeBodyConfiguration, WholeBodyPoseGoal> goal;
  std::string planner = "RRTConnect";
  PlannerParams params;
  double timeout = 10.0;  // s of planning
  std::optional<std::uint64_t> seed;
  CollisionOptions collision;   // sources and the arm's padding (moving variables: the arm's)
  double base_padding = 0.02;   // m around the base's shapes
  double turn_weight = 0.25;    // m of driving one radian of turning costs
  double arm_weight = 0.2;      // m one radian of arm joint motion costs
  double velocity_scale = 1.0;  // of the arm's joint limits
  double acceleration_scale = 1.0;
  BaseMotionLimits base_limits;
  double margin = 1.0;  // m around start and goal the base may use (without walls around them)
};

struct WholeBodyPlanResult {
  bool success = false;
  std::string error;
  std::string planner;
  double planning_time = 0.0;  // s
  double simplify_time = 0.0;  // s
  std::size_t validity_checks = 0;
  WholeBodyConfiguration start;
  WholeBodyConfiguration goal;  // for a pose goal: the configuration IK chose
  std::vector<int> arm_variables;
  std::vector<std::string> arm_joint_names;
  std::vector<WholeBodyConfiguration> path;  // waypoints
  // The motion timed, on one clock: the arm's joints, and the base's part as a base plan (its
  // path the turn and drive pieces, its trajectory the timed poses and twists) that the base
  // executor follows.
  Trajectory arm_trajectory;
  std::shared_ptr<BasePlanResult> base;
  double base_travel = 0.0;              // m driven
  double base_turn = 0.0;                // rad turned
  double arm_path_length = 0.0;          // rad, joint space
  double ee_path_length = 0.0;           // m, the end effector's origin in the world
  std::vector<Eigen::Vector3d> ee_path;  // the end effector in the world at the timed samples
  // The final path was checked every kWholeBodyCheckStep of travel of any point of the robot,
  // with its paddings: it keeps at least the padding minus half that step everywhere.
  bool valid = false;
  // What the path was checked with (execution re-checks it against the world as it is then).
  CollisionOptions collision;
  double turn_weight = 0.25;
  double base_reach = 1.0;  // m: how far any point of the robot can be from the root's axis
};
constexpr double kWholeBodyCheckStep = 0.004;  // m

struct WholeBodyPlanProblem;
using WholeBodyPlanProblemPtr = std::shared_ptr<const WholeBodyPlanProblem>;

WholeBodyPlanProblemPtr prepare_whole_body_plan(const PlanningScenePtr& scene,
                                                const WholeBodyPlanRequest& request);
WholeBodyPlanResult solve_whole_body_plan(const WholeBodyPlanProblemPtr& problem,
                                          const std::function<bool()>& cancelled = {});
// True when the plan's path is still clear in `scene` (the world now): checked as the final path
// was, every kWholeBodyCheckStep of travel, with half a step of padding (none beyond it).
bool whole_body_path_clear(const PlanningScenePtr& scene, const WholeBodyPlanResult& plan);

WholeBodyPlanResult plan_whole_body(const PlanningScenePtr& scene,
                                    const WholeBodyPlanRequest& request,
                                    const std::function<bool()>& cancelled = {});

}  // namespace porthos::planning
