#include "porthos/planning/whole_body_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "porthos/planning/ik.hpp"
#include "porthos/planning/plan_request_error.hpp"
#include "whole_body_problem.hpp"

namespace porthos::planning {

namespace {

std::vector<double> arm_values(const JointVector& q, const std::vector<int>& arm) {
  std::vector<double> out;
  out.reserve(arm.size());
  for (int v : arm) out.push_back(q[v]);
  return out;
}

// Measured joints may sit a little past a limit (a servo holding against gravity): such a start
// is moved onto the limit; further out, it is refused.
constexpr double kLimitSlack = 0.02;  // rad

void nudge_into_limits(const RobotModel& robot, const std::vector<int>& arm,
                       std::vector<double>& values) {
  for (std::size_t k = 0; k < arm.size(); ++k) {
    const auto& variable = robot.variables()[arm[k]];
    const auto& limits = variable.limits;
    if (values[k] < limits.lower - kLimitSlack || values[k] > limits.upper + kLimitSlack) {
      throw PlanRequestError(ErrorCode::start_out_of_limits,
                             "the start: " + variable.name + " = " + std::to_string(values[k]) +
                                 " rad is outside [" + std::to_string(limits.lower) + ", " +
                                 std::to_string(limits.upper) + "] rad");
    }
    values[k] = std::clamp(values[k], limits.lower, limits.upper);
  }
}

void check_request(const WholeBodyPlanRequest& request) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw PlanRequestError(ErrorCode::out_of_range, what);
  };
  require(
      request.timeout > 0.0 && request.timeout <= kMaxPlanningTimeout,
      "timeout must be in (0, " + std::to_string(static_cast<int>(kMaxPlanningTimeout)) + "] s");
  require(request.velocity_scale > 0.0 && request.velocity_scale <= 1.0 &&
              request.acceleration_scale > 0.0 && request.acceleration_scale <= 1.0,
          "velocity and acceleration scales must be in (0, 1]");
  require(request.turn_weight > 0.0 && request.arm_weight > 0.0 && request.margin >= 0.0,
          "turn_weight and arm_weight must be > 0, margin >= 0");
  require(request.base_limits.max_v > 0.0 && request.base_limits.max_omega > 0.0 &&
              request.base_limits.max_accel > 0.0 && request.base_limits.max_alpha > 0.0,
          "the base's limits must be > 0");
  check_geometric_planner(request.planner, request.params);
}

// Where the root may stand: the walls around start and goal, else both with the margin.
Bounds2D bounds_around(const WholeBodyPlanProblem& problem, const BaseCollisionChecker& checker) {
  const auto inside = [](const Bounds2D& b, const Pose2D& p) {
    return p.x >= b.x_low && p.x <= b.x_high && p.y >= b.y_low && p.y <= b.y_high;
  };
  const auto& a = problem.start.base;
  const auto& b = problem.goal.base;
  const double m = problem.request.margin;
  Bounds2D around{std::min(a.x, b.x) - m, std::max(a.x, b.x) + m, std::min(a.y, b.y) - m,
                  std::max(a.y, b.y) + m};
  const auto walls = checker.world_extent();
  return walls && inside(*walls, a) && inside(*walls, b) ? *walls : around;
}

// How far any point of the robot can be from the root's vertical axis: the base's own extent, or
// the arm's shoulder axis offset plus the arm's reach about it.
double base_reach(const WholeBodyPlanProblem& problem, const BaseCollisionChecker& base_only) {
  const auto& robot = *problem.scene->robot;
  const TravelBound arm(robot, problem.arm, problem.scene->attached);
  const Eigen::Vector3d shoulder =
      link_pose(robot, problem.scene->current, robot.link_index("link1")).translation();
  return std::max(base_only.footprint_radius(), shoulder.head<2>().norm() + arm.reach().front());
}

void refuse_if_invalid(const WholeBodyPlanProblem& problem, const WholeBodyConfiguration& c,
                       ErrorCode code, const std::string& what) {
  WholeBodyChecker padded(problem);
  if (padded.valid(c)) return;
  WholeBodyChecker bare(problem, 0.0, 0.0);
  const bool in_padding = bare.valid(c);
  throw PlanRequestError(
      in_padding && code == ErrorCode::start_in_collision ? ErrorCode::start_within_padding : code,
      what + (in_padding ? " is within the collision padding of the world" : " is in collision"));
}

}  // namespace

std::optional<WholeBodyConfiguration> pose_goal_at(const WholeBodyPlanProblem& problem,
                                                   WholeBodyChecker& checker, const Pose2D& base,
                                                   int attempts) {
  const auto& goal = std::get<WholeBodyPoseGoal>(problem.request.goal);
  IkRequest ik;
  ik.target = root_at(*problem.scene, base).inverse() * goal.target;
  ik.position_tolerance = goal.position_tolerance;
  ik.orientation_tolerance = goal.orientation_tolerance;
  ik.orientation = goal.orientation;
  ik.max_attempts = attempts;
  ik.seed = problem.request.seed.value_or(1);
  ik.accept = [&](const JointVector& q) {
    return checker.valid({base, arm_values(q, problem.arm)});
  };
  const auto result = solve_ik(*problem.scene->robot, problem.arm, problem.scene->current, ik);
  if (result.solutions.empty()) return std::nullopt;
  return WholeBodyConfiguration{base, arm_values(result.solutions.front(), problem.arm)};
}

WholeBodyPlanProblemPtr prepare_whole_body_plan(const PlanningScenePtr& scene,
                                                const WholeBodyPlanRequest& request) {
  check_request(request);
  auto problem = std::make_shared<WholeBodyPlanProblem>();
  problem->scene = scene;
  problem->request = request;
  problem->request.planner = canonical_planner_name(request.planner, geometric_planner_names());
  problem->arm = scene->robot->group("arm");
  problem->start = {base_pose_2d(*scene), arm_values(scene->current, problem->arm)};
  nudge_into_limits(*scene->robot, problem->arm, problem->start.arm);
  if (const auto* c = std::get_if<WholeBodyConfiguration>(&request.goal)) {
    if (c->arm.size() != problem->arm.size()) {
      throw PlanRequestError(ErrorCode::invalid_goal, "the goal needs every arm joint");
    }
    const auto& variables = scene->robot->variables();
    for (std::size_t k = 0; k < c->arm.size(); ++k) {
      const auto& limits = variables[problem->arm[k]].limits;
      if (!(c->arm[k] >= limits.lower && c->arm[k] <= limits.upper)) {
        throw PlanRequestError(ErrorCode::out_of_range,
                               variables[problem->arm[k]].name + " = " + std::to_string(c->arm[k]) +
                                   " rad is outside [" + std::to_string(limits.lower) + ", " +
                                   std::to_string(limits.upper) + "] rad");
      }
    }
    problem->goal = *c;
  } else {
    problem->goal = problem->start;  // until IK chooses (below, or while solving)
    problem->goal_known = false;
  }
  BaseCollisionOptions base_only;
  base_only.without_variables = problem->arm;
  const BaseCollisionChecker checker(scene, base_only);
  problem->base_reach = base_reach(*problem, checker);
  refuse_if_invalid(*problem, problem->start, ErrorCode::start_in_collision, "the start");
  if (std::holds_alternative<WholeBodyConfiguration>(request.goal)) {
    refuse_if_invalid(*problem, problem->goal, ErrorCode::goal_in_collision, "the goal");
  } else if (WholeBodyChecker padded(*problem);
             auto here = pose_goal_at(*problem, padded, problem->start.base, 200)) {
    problem->goal = *here;  // reachable without driving
    problem->goal_known = true;
  }
  problem->bounds = bounds_around(*problem, checker);
  return problem;
}

Bounds2D plane_bounds(const WholeBodyPlanProblem& problem) {
  BaseCollisionOptions base_only;
  base_only.without_variables = problem.arm;
  return bounds_around(problem, BaseCollisionChecker(problem.scene, base_only));
}

}  // namespace porthos::planning
