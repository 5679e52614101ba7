#pragma once
// Where the base should stand to reach something with the arm (MoveIt users know it as "base
// placement" or inverse reachability). Candidates are base poses around the target, laid out so
// the target sits where the arm reaches well (ahead of the shoulder, at a comfortable horizontal
// distance), tried nearest first: the travel from where the robot stands plus its turning. A
// candidate is kept when the whole robot standing there, in its current posture and holding what
// it holds, is collision-free with the known objects (with a margin so the drive can get there),
// and when `works` accepts the scene with the base moved there (e.g. IK of a grasp), and moved
// by the drive's stopping error around there; `works` sees the candidate itself last.
//
// Pure planning: no simulation, no server (the pick and place tasks use it, server/tasks/).

#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "porthos/planning/diff_drive.hpp"
#include "porthos/planning/planning_scene.hpp"

namespace porthos::planning {

struct BasePlacementOptions {
  // The target's horizontal distance from the arm's shoulder (link1), m, and its bearing in the
  // base frame, rad (0 = straight ahead): where the Cyton's 0.5 m reach leaves room to approach.
  std::vector<double> reach{0.22, 0.26, 0.30, 0.34, 0.38};
  std::vector<double> bearings{-0.6, -0.4, -0.2, 0.0, 0.2, 0.4};
  int headings = 32;          // base headings tried around the target, evenly spread
  double padding = 0.05;      // m around the robot's shapes at the candidate pose
  double turn_weight = 0.25;  // m of travel one radian of turning costs
  int max_tried = 60;         // collision-free candidates handed to `works` at most
  // The base stops about this far from a goal (m): a candidate must also work from the poses
  // this far ahead of it, behind, left and right. 0: the candidate alone.
  double stop_error = 0.02;
};

struct BasePlacement {
  Pose2D pose;          // where the root link should stand
  double travel = 0.0;  // m in the plane from where it stands
  double turn = 0.0;    // rad, the heading change
  int candidates = 0;   // poses generated
  int tried = 0;        // collision-free ones handed to `works`
};

// The robot's scene with its base moved to `pose` (its height kept, upright).
PlanningScenePtr with_base_at(const PlanningScene& scene, const Pose2D& pose);

// The nearest base pose from which `works` holds, or nullopt; `searched`, when given, says how
// hard it looked either way.
std::optional<BasePlacement> place_base(const PlanningScenePtr& scene,
                                        const Eigen::Vector2d& target,
                                        const std::function<bool(const PlanningScenePtr&)>& works,
                                        const BasePlacementOptions& options = {},
                                        BasePlacement* searched = nullptr);

}  // namespace porthos::planning
