// Straight-line end effector motion (CartesianGoal): one IK solution per step along the lines,
// each seeded by the one before, then the same exact check and timing as a sampled plan.

#include <chrono>
#include <cmath>
#include <sstream>

#include "arm_problem.hpp"
#include "porthos/planning/ik.hpp"
#include "porthos/planning/kinematics.hpp"
#include "porthos/planning/swept_path.hpp"

namespace porthos::planning::detail {

namespace {

constexpr double kStepPositionTolerance = 2e-4;     // m: each step's pose, well inside a step
constexpr double kStepOrientationTolerance = 2e-3;  // rad
constexpr std::size_t kMaxSteps = 20000;
constexpr std::size_t kMaxWaypoints = 100;

int steps_between(const Isometry& a, const Isometry& b, double step) {
  const double length = (b.translation() - a.translation()).norm();
  const double angle = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
  const double steps = std::ceil(std::max(length / step, angle / kCartesianAngleStep) - 1e-9);
  return static_cast<int>(std::clamp(steps, 1.0, 1e9));  // a huge path is refused by its count
}

Isometry interpolate(const Isometry& a, const Isometry& b, double s) {
  Isometry out = Isometry::Identity();
  out.translation() = a.translation() + s * (b.translation() - a.translation());
  out.linear() =
      Eigen::Quaterniond(a.linear()).slerp(s, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  return out;
}

std::vector<double> group_values(const JointVector& q, const std::vector<int>& vars) {
  std::vector<double> out;
  out.reserve(vars.size());
  for (int v : vars) out.push_back(q[v]);
  return out;
}

double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t =
      ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

std::string format(double value, int precision = 3) {
  std::ostringstream out;
  out.precision(precision);
  out << std::fixed << value;
  return out.str();
}

struct Walk {
  std::vector<std::vector<double>> path;  // group values, the start first
  double fraction = 1.0;                  // of the steps
  std::string stopped;                    // why it stopped early
  bool cancelled = false;
};

// Walks the lines step by step until the end, or the first step that cannot be taken.
Walk walk(const ArmPlanProblem& problem, const std::vector<Isometry>& corners,
          CollisionChecker& checker, const std::function<bool()>& cancelled) {
  const auto& robot = *problem.scene->robot;
  const auto& goal = std::get<CartesianGoal>(problem.request.goal);
  const auto& vars = problem.variables;
  std::size_t total_steps = 0;
  for (std::size_t w = 1; w < corners.size(); ++w) {
    total_steps += steps_between(corners[w - 1], corners[w], goal.step);
  }
  Walk out;
  JointVector q = problem.start;
  out.path.push_back(group_values(q, vars));
  std::size_t achieved = 0;
  for (std::size_t w = 1; w < corners.size() && out.stopped.empty(); ++w) {
    const int n = steps_between(corners[w - 1], corners[w], goal.step);
    for (int k = 1; k <= n && out.stopped.empty(); ++k) {
      if (cancelled && cancelled()) {
        out.cancelled = true;
        return out;
      }
      IkRequest ik;
      ik.target = interpolate(corners[w - 1], corners[w], static_cast<double>(k) / n);
      ik.position_tolerance = kStepPositionTolerance;
      ik.orientation_tolerance = kStepOrientationTolerance;
      ik.max_attempts = 2;  // the previous step, then once near it (never anywhere: no jumps)
      const auto solved = solve_ik(robot, vars, q, ik);
      const std::string where =
          " at " + format(static_cast<double>(achieved) / total_steps * 100, 0) + "% of the path";
      if (solved.solutions.empty()) {
        out.stopped = "no IK solution" + where + " (joint limits or out of reach)";
        break;
      }
      const JointVector& next = solved.solutions.front();
      for (int v : vars) {
        if (std::abs(next[v] - q[v]) > goal.max_joint_jump && out.stopped.empty()) {
          out.stopped = "joint '" + robot.variables()[v].name + "' would jump " +
                        format(std::abs(next[v] - q[v])) + " rad" + where + " (max_joint_jump " +
                        format(goal.max_joint_jump) + ")";
        }
      }
      if (out.stopped.empty() && !checker.valid(next)) {  // checks nothing without avoid_collisions
        out.stopped = "collision" + where + ": " + describe(checker.contacts(next));
      }
      if (!out.stopped.empty()) break;
      q = next;
      out.path.push_back(group_values(q, vars));
      ++achieved;
    }
  }
  out.fraction = total_steps > 0 ? static_cast<double>(achieved) / total_steps : 1.0;
  return out;
}

}  // namespace

void check_cartesian(const ArmPlanProblem& problem, const CartesianGoal& goal) {
  if (goal.waypoints.empty() || goal.waypoints.size() > kMaxWaypoints) {
    throw PlanRequestError(
        ErrorCode::invalid_goal,
        "a Cartesian path takes 1 to " + std::to_string(kMaxWaypoints) + " waypoints");
  }
  if (!(goal.step >= 0.0005 && goal.step <= 0.1)) {
    throw PlanRequestError(ErrorCode::out_of_range, "cartesian.step must be in [0.0005, 0.1] m");
  }
  if (!(goal.max_joint_jump > 0.0 && goal.max_joint_jump <= 3.15)) {
    throw PlanRequestError(ErrorCode::out_of_range,
                           "cartesian.max_joint_jump must be in (0, 3.15] rad");
  }
  if (!(goal.min_fraction > 0.0 && goal.min_fraction <= 1.0)) {
    throw PlanRequestError(ErrorCode::out_of_range, "cartesian.min_fraction must be in (0, 1]");
  }
  const auto& robot = *problem.scene->robot;
  Isometry from = link_pose(robot, problem.start, robot.end_effector());
  std::size_t steps = 0;
  for (const auto& to : goal.waypoints) {
    if (!to.matrix().allFinite()) {
      throw PlanRequestError(ErrorCode::invalid_goal, "a Cartesian waypoint is not finite");
    }
    steps += static_cast<std::size_t>(
        std::min(steps_between(from, to, goal.step), static_cast<int>(kMaxSteps) + 1));
    from = to;
  }
  if (steps > kMaxSteps) {
    throw PlanRequestError(ErrorCode::out_of_range,
                           "the Cartesian path needs more than " + std::to_string(kMaxSteps) +
                               " steps of " + format(goal.step, 4) +
                               " m (or 0.02 rad): use a larger step or a shorter path");
  }
}

ArmPlanResult solve_cartesian(const ArmPlanProblem& problem,
                              const std::function<bool()>& cancelled) {
  const auto started = std::chrono::steady_clock::now();
  const auto& robot = *problem.scene->robot;
  const auto& request = problem.request;
  const auto& goal = std::get<CartesianGoal>(request.goal);
  const auto& vars = problem.variables;

  ArmPlanResult result;
  result.planner = "cartesian";
  result.variables = vars;
  result.collision = collision_options(request, vars);
  if (!goal.avoid_collisions) {
    // Checked against nothing, so execution does not re-check it against the world either.
    result.collision.objects = false;
    result.collision.octomap = false;
    result.collision.self = false;
  }
  for (int v : vars) result.joint_names.push_back(robot.variables()[v].name);
  CollisionChecker checker(problem.scene, result.collision);

  std::vector<Isometry> corners{link_pose(robot, problem.start, robot.end_effector())};
  corners.insert(corners.end(), goal.waypoints.begin(), goal.waypoints.end());
  const auto walked = walk(problem, corners, checker, cancelled);
  if (walked.cancelled) {
    result.error = "canceled";
    return result;
  }
  const std::string& stopped = walked.stopped;
  result.path = walked.path;
  result.fraction = walked.fraction;
  result.validity_checks = checker.checks();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  if (result.fraction + 1e-12 < goal.min_fraction || result.path.size() < 2) {
    result.error = "only " + format(result.fraction * 100, 1) +
                   "% of the Cartesian path can be followed (min_fraction " +
                   format(goal.min_fraction, 2) + "): " + stopped;
    result.path.clear();
    result.planning_time = elapsed();
    return result;
  }

  // The same final check as a sampled plan: every point of the motion keeps the padding.
  SweptPathChecker exact(problem.scene, result.collision, vars, problem.start,
                         {result.path.front(), result.path.back()}, request.swept_spacing);
  result.valid = exact.clear_path(result.path);
  result.min_clearance = exact.min_clearance(result.path);
  result.validity_checks += exact.checks();
  result.path_length = path_length(result.path);
  time_and_measure(result, problem);
  for (const auto& sample : result.trajectory.positions) {
    const Eigen::Vector3d ee =
        link_pose(robot, full_vector(problem.start, vars, sample.data()), robot.end_effector())
            .translation();
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t w = 1; w < corners.size(); ++w) {
      nearest = std::min(
          nearest, distance_to_segment(ee, corners[w - 1].translation(), corners[w].translation()));
    }
    result.max_line_deviation = std::max(result.max_line_deviation, nearest);
  }
  if (!result.valid) {
    result.error = "the path comes closer than the padding between its steps";
    // An end that barely keeps the padding cannot be proved: say so, it is not a near miss.
    if (exact.endpoint_margins().back() <= 0.0) {
      result.error += " (its end keeps less than " + format(exact.finest_level() * 1000) +
                      " mm beyond the padding: the check proves the motion into an end only "
                      "where it keeps that much more)";
    }
  }
  result.success = result.valid;
  result.planning_time = elapsed();
  if (result.success && !stopped.empty()) result.error = "stopped early: " + stopped;
  return result;
}

}  // namespace porthos::planning::detail
