// Timing a whole-body path: each steering segment becomes its turn, drive and turn pieces, and
// the path a joint-space path in R^(n+2): the arm's joints, the base's unwrapped heading and its
// signed distance driven. Along every piece only one of the base's two coordinates changes, so the
// arm planner's time parameterisation (velocity and acceleration limits per coordinate) times
// base and arm together, and the poses are recovered exactly by integrating the drive along the
// heading.

#include <cmath>

#include "porthos/planning/kinematics.hpp"
#include "turn_drive_turn.hpp"
#include "whole_body_problem.hpp"

namespace porthos::planning {

namespace {

// Vertices of the timing path, with the steering pieces' end poses alongside (the base plan's
// path).
struct TimingPath {
  std::vector<std::vector<double>> vertices;  // arm joints, heading (unwrapped), distance driven
  std::vector<Pose2D> poses;
};

std::vector<double> vertex(const std::vector<double>& arm, double heading, double driven) {
  std::vector<double> v = arm;
  v.push_back(heading);
  v.push_back(driven);
  return v;
}

TimingPath timing_path(const std::vector<WholeBodyConfiguration>& path, double w) {
  TimingPath out;
  double heading = path.front().base.theta;
  double driven = 0.0;
  out.vertices.push_back(vertex(path.front().arm, heading, driven));
  out.poses.push_back(path.front().base);
  for (std::size_t k = 1; k < path.size(); ++k) {
    const auto& a = path[k - 1];
    const auto& b = path[k];
    const auto m = turn_drive_turn(a.base, b.base);
    const double length = m.length(w);
    const double pieces[3] = {w * std::abs(m.first_turn), std::abs(m.drive),
                              w * std::abs(m.second_turn)};
    double done = 0.0;
    for (int p = 0; p < 3; ++p) {
      if (pieces[p] <= 0.0 && !(p == 2 && length <= 0.0)) continue;
      done += pieces[p];
      const double t = length > 0.0 ? done / length : 1.0;
      if (p == 0) heading += m.first_turn;
      if (p == 1) driven += m.drive;
      if (p == 2) heading += m.second_turn;
      out.vertices.push_back(vertex(between(a, b, t, w).arm, heading, driven));
      out.poses.push_back(m.at(a.base, t, w));
    }
  }
  return out;
}

TimingLimits timing_limits(const WholeBodyPlanProblem& problem) {
  const auto& request = problem.request;
  TimingLimits limits;
  for (int v : problem.arm) {
    const auto& joint = problem.scene->robot->variables()[v].limits;
    limits.velocity.push_back(joint.velocity * request.velocity_scale);
    limits.acceleration.push_back(joint.acceleration * request.acceleration_scale);
  }
  limits.velocity.push_back(request.base_limits.max_omega);
  limits.acceleration.push_back(request.base_limits.max_alpha);
  limits.velocity.push_back(request.base_limits.max_v);
  limits.acceleration.push_back(request.base_limits.max_accel);
  return limits;
}

// The base's timed poses, integrated along the timed heading and distance.
BaseTrajectory base_trajectory(const Trajectory& timed, const Pose2D& start, std::size_t arm) {
  BaseTrajectory out;
  Pose2D pose = start;
  for (std::size_t i = 0; i < timed.time.size(); ++i) {
    const auto& q = timed.positions[i];
    if (i > 0) {
      const auto& before = timed.positions[i - 1];
      const double ds = q[arm + 1] - before[arm + 1];
      const double mid = 0.5 * (q[arm] + before[arm]);
      pose.x += ds * std::cos(mid);
      pose.y += ds * std::sin(mid);
    }
    pose.theta = std::remainder(q[arm], 2.0 * M_PI);
    out.time.push_back(timed.time[i]);
    out.poses.push_back(pose);
    out.twists.push_back({timed.velocities[i][arm + 1], timed.velocities[i][arm]});
  }
  return out;
}

Trajectory arm_columns(const Trajectory& timed, std::size_t arm) {
  Trajectory out;
  out.time = timed.time;
  const auto head = [arm](const std::vector<double>& v) {
    return std::vector<double>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(arm));
  };
  for (std::size_t i = 0; i < timed.time.size(); ++i) {
    out.positions.push_back(head(timed.positions[i]));
    out.velocities.push_back(head(timed.velocities[i]));
    out.accelerations.push_back(head(timed.accelerations[i]));
  }
  return out;
}

void measure(const WholeBodyPlanProblem& problem, WholeBodyPlanResult& result) {
  const auto& robot = *problem.scene->robot;
  JointVector q = problem.scene->current;
  const auto& timed = result.arm_trajectory.positions;
  for (std::size_t i = 0; i < timed.size(); ++i) {
    for (std::size_t k = 0; k < problem.arm.size(); ++k) q[problem.arm[k]] = timed[i][k];
    const Isometry root = root_at(*problem.scene, result.base->trajectory.poses[i]);
    const Eigen::Vector3d ee = root * link_pose(robot, q, robot.end_effector()).translation();
    if (i > 0) result.ee_path_length += (ee - result.ee_path.back()).norm();
    result.ee_path.push_back(ee);
  }
  for (std::size_t k = 1; k < result.path.size(); ++k) {
    const auto m = turn_drive_turn(result.path[k - 1].base, result.path[k].base);
    result.base_travel += std::abs(m.drive);
    result.base_turn += std::abs(m.first_turn) + std::abs(m.second_turn);
    double sum = 0.0;
    for (std::size_t j = 0; j < problem.arm.size(); ++j) {
      const double d = result.path[k].arm[j] - result.path[k - 1].arm[j];
      sum += d * d;
    }
    result.arm_path_length += std::sqrt(sum);
  }
}

}  // namespace

void time_whole_body_path(const WholeBodyPlanProblem& problem, WholeBodyPlanResult& result) {
  const auto path = timing_path(result.path, problem.request.turn_weight);
  const std::size_t arm = problem.arm.size();
  const auto timed = time_parameterize(path.vertices, timing_limits(problem));
  result.arm_trajectory = arm_columns(timed, arm);
  auto base = std::make_shared<BasePlanResult>();
  base->success = true;
  base->planner = result.planner;
  base->mode = "turn_drive_turn";
  base->path = path.poses;
  base->path_states = path.poses.size();
  base->goal = result.goal.base;
  base->bounds = problem.bounds;
  base->trajectory = base_trajectory(timed, result.start.base, arm);
  base->dense = base->trajectory.poses;
  base->path_length = planning::path_length(base->dense);
  base->path_duration = base->trajectory.duration();
  const Pose2D end = base->dense.back();
  base->goal_position_error = std::hypot(end.x - base->goal.x, end.y - base->goal.y);
  base->goal_yaw_error = std::abs(std::remainder(end.theta - base->goal.theta, 2.0 * M_PI));
  base->closing = closing_motion(end, base->goal);
  base->collision.objects = problem.request.collision.objects;
  base->collision.octomap = problem.request.collision.octomap;
  base->collision.padding = problem.request.base_padding;
  base->collision.without_variables = problem.arm;
  result.base = std::move(base);
  measure(problem, result);
}

}  // namespace porthos::planning
