#pragma once
// Paths that keep their margin at every point, not only at the states checked.
//
// TravelBound gives, for a straight joint-space step, an upper bound on how far any point of the
// robot (and of what it holds) moves: the sum over the moving joints of |dq_j| times the farthest
// any point downstream of joint j can be from its axis (link offsets summed along the chain plus
// each link's shape extents: a bound that holds in every configuration). SweptPathChecker splits
// each motion into steps of at most `spacing` of that travel and checks every step's end with the
// robot padded by `padding + spacing / 2`: any configuration between two checked ones lies within
// spacing / 2 of one of them, so the robot keeps `padding` from the world all the way. Where
// such a check fails (close to the world, e.g. next to a start or goal that keeps little more
// than the padding) the check falls back on conservative advancement: a configuration whose
// distance to the world is padding + m covers every configuration within travel m, so the
// covered part of the motion grows by m at a time. The start and goals need only keep `padding`
// themselves (they are where the robot is, or must be). Self-collision is checked at the same
// configurations, unpadded.

#include <memory>
#include <vector>

#include "porthos/planning/collision_checker.hpp"
#include "porthos/planning/planning_scene.hpp"

namespace porthos::planning {

class TravelBound {
 public:
  // `variables`: the moving variables (a group), in the order of the values given to travel().
  TravelBound(const RobotModel& robot, const std::vector<int>& variables,
              const std::vector<AttachedObject>& attached = {});

  // m: no point of the robot moves farther between configurations a and b (group order values).
  double travel(const std::vector<double>& a, const std::vector<double>& b) const;
  double travel(const std::vector<double>& a, const double* b) const;  // b: reach().size() values
  // m per rad (or per m), per variable.
  const std::vector<double>& reach() const { return reach_; }

 private:
  std::vector<double> reach_;
};

class SweptPathChecker {
 public:
  // `full_start`: the full joint vector the group's values are written into; `endpoints`: the
  // start and goals (group values), already known to keep options.padding.
  SweptPathChecker(const PlanningScenePtr& scene, CollisionOptions options,
                   const std::vector<int>& variables, JointVector full_start,
                   std::vector<std::vector<double>> endpoints, double spacing);

  // True when every point of the straight motion from a to b keeps options.padding (a is
  // assumed checked already).
  bool clear_motion(const std::vector<double>& a, const std::vector<double>& b);
  bool clear_path(const std::vector<std::vector<double>>& path);
  // The smallest distance from the robot to the world at up to `samples` configurations spread
  // along the path (m; the padding not included).
  double min_clearance(const std::vector<std::vector<double>>& path, int samples = 48);

  std::size_t checks() const { return checker_.checks(); }
  double spacing() const { return spacing_; }
  // m: each endpoint's distance to the world beyond the padding (0 when it keeps no more).
  const std::vector<double>& endpoint_margins() const { return endpoint_margins_; }

 private:
  // Conservative advancement gives up below this step (m) or after this many steps a motion.
  static constexpr double kMinimumAdvance = 1e-4;
  static constexpr int kMaximumAdvances = 64;

  JointVector full(const std::vector<double>& values) const;
  // An endpoint's distance to the world beyond the padding (m); -1 for other configurations.
  double endpoint_margin(const std::vector<double>& values) const;
  double margin(const JointVector& q);  // distance to the world less the padding (m)

  std::vector<int> variables_;
  JointVector start_;
  std::vector<std::vector<double>> endpoints_;
  std::vector<double> endpoint_margins_;  // m, beyond the padding, per endpoint
  TravelBound bound_;
  CollisionChecker checker_;   // padded by padding + spacing / 2
  CollisionChecker distance_;  // the world only, unpadded: clearances
  CollisionChecker self_;      // self-collision only, for the advancement's configurations
  double padding_;
  double spacing_;
};

}  // namespace porthos::planning
