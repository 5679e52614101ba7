#include "porthos/planning/base_placement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "porthos/planning/base_collision.hpp"

namespace porthos::planning {

namespace {

double angle_between(double a, double b) {
  return std::abs(std::remainder(a - b, 2.0 * std::numbers::pi));
}

}  // namespace

PlanningScenePtr with_base_at(const PlanningScene& scene, const Pose2D& pose) {
  auto moved = std::make_shared<PlanningScene>(scene);
  Isometry base = Isometry::Identity();
  base.translation() = Eigen::Vector3d(pose.x, pose.y, scene.base_pose.translation().z());
  base.linear() = Eigen::AngleAxisd(pose.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  moved->base_pose = base;
  return moved;
}

std::optional<BasePlacement> place_base(const PlanningScenePtr& scene,
                                        const Eigen::Vector2d& target,
                                        const std::function<bool(const PlanningScenePtr&)>& works,
                                        const BasePlacementOptions& options,
                                        BasePlacement* searched) {
  const auto& robot = *scene->robot;
  // The shoulder in the root frame; link1's origin does not move with the arm's joints.
  const Eigen::Vector3d shoulder =
      link_pose(robot, scene->current, robot.link_index("link1")).translation();
  const Pose2D here = base_pose_2d(*scene);

  struct Candidate {
    Pose2D pose;
    double cost = 0.0;
  };
  std::vector<Candidate> candidates;
  for (int h = 0; h < options.headings; ++h) {
    const double heading = 2.0 * std::numbers::pi * h / options.headings;
    const Eigen::Rotation2Dd turn(heading);
    for (const double reach : options.reach) {
      for (const double bearing : options.bearings) {
        // The target at `reach` from the shoulder along `bearing`, in the base frame; the base's
        // origin where that puts the target in the world.
        const Eigen::Vector2d in_base =
            shoulder.head<2>() + reach * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
        const Eigen::Vector2d origin = target - turn * in_base;
        const Pose2D pose{origin.x(), origin.y(), std::remainder(heading, 2.0 * std::numbers::pi)};
        const double travel = std::hypot(pose.x - here.x, pose.y - here.y);
        candidates.push_back(
            {pose, travel + options.turn_weight * angle_between(pose.theta, here.theta)});
      }
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });

  BasePlacement out;
  out.candidates = static_cast<int>(candidates.size());
  BaseCollisionOptions collision;
  collision.padding = options.padding;
  BaseCollisionChecker checker(scene, collision);
  // The poses the base may stop at around `pose`, then `pose` itself.
  const auto works_around = [&](const Pose2D& pose) {
    if (options.stop_error > 0) {
      const double c = std::cos(pose.theta) * options.stop_error;
      const double s = std::sin(pose.theta) * options.stop_error;
      for (const auto& [dx, dy] : {std::pair{c, s}, {-c, -s}, {-s, c}, {s, -c}}) {
        if (!works(with_base_at(*scene, {pose.x + dx, pose.y + dy, pose.theta}))) return false;
      }
    }
    return works(with_base_at(*scene, pose));
  };
  std::optional<BasePlacement> found;
  for (const auto& candidate : candidates) {
    if (out.tried >= options.max_tried) break;
    if (!checker.valid(candidate.pose)) continue;
    ++out.tried;
    if (!works_around(candidate.pose)) continue;
    out.pose = candidate.pose;
    out.travel = std::hypot(candidate.pose.x - here.x, candidate.pose.y - here.y);
    out.turn = angle_between(candidate.pose.theta, here.theta);
    found = out;
    break;
  }
  if (searched != nullptr) *searched = out;
  return found;
}

}  // namespace porthos::planning
