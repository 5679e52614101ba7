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
// such a check fails next to a start or goal that keeps little more than the padding, the check
// advances by finer steps (a check at padding + l covers travel 2 l), halving l down to
// spacing / 32 while none passes: conservative advancement with padded collision checks, no
// distance queries. The start and goals need only keep `padding` themselves (they are where the
// robot is, or must be), but a goal that keeps less than spacing / 32 more leaves the last
// stretch into it unproved, and its motion is refused. Self-collision is checked at the same
// configurations, unpadded.
// Where boxes around the shapes prove that the robot may move farther than that from a
// configuration (CollisionChecker::free_travel: the world kept at the padding, the parts that
// may not touch apart), one evaluation covers that stretch instead.
// Elsewhere the planner keeps half a spacing more than the padding, so a failed check there
// means a motion too close to the world.

#include <memory>
#include <utility>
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
  SweptPathChecker(const PlanningScenePtr& scene, const CollisionOptions& options,
                   const std::vector<int>& variables, JointVector full_start,
                   std::vector<std::vector<double>> endpoints, double spacing);

  // Conservative advancement runs only within this many spacings (of travel) of a start or goal,
  // and gives up after kMaximumAdvances steps a motion.
  static constexpr double kNearEndSpacings = 8.0;
  static constexpr int kFinerLevels = 4;  // steps down to spacing / 2^(kFinerLevels + 1)
  static constexpr int kMaximumAdvances = 64;
  // Leaps by boxes' proofs go at most this far (m) and pause for this many spacings where they
  // fail.
  static constexpr double kLeapCap = 0.1;
  static constexpr double kLeapPause = 4.0;

  // True when every point of the straight motion from a to b keeps options.padding (a is
  // assumed checked already).
  bool clear_motion(const std::vector<double>& a, const std::vector<double>& b);
  bool clear_path(const std::vector<std::vector<double>>& path);
  // The smallest distance from the robot to the world at up to `samples` configurations spread
  // along the path (m; the padding not included).
  double min_clearance(const std::vector<std::vector<double>>& path, int samples = 12);

  std::size_t checks() const;  // configurations checked or proved free (free_travel)
  double spacing() const { return spacing_; }
  // m beyond the padding: the least margin an end must keep for the motion into it to be proved.
  double finest_level() const { return finer_.back().extra; }
  // m: a lower bound on each endpoint's distance to the world beyond the padding (the largest
  // check padding it passes beyond it; 0 when it keeps no more).
  const std::vector<double>& endpoint_margins() const { return endpoint_margins_; }

 private:
  bool check_motion(const std::vector<double>& a, const std::vector<double>& b);
  JointVector full(const std::vector<double>& values) const;
  // An endpoint's margin (m); -1 for other configurations.
  double endpoint_margin(const std::vector<double>& values) const;
  // The largest check padding beyond the padding q passes (m; 0 when none).
  double margin_level(const JointVector& q);

  struct Level {
    double extra;  // m beyond the padding
    std::unique_ptr<CollisionChecker> checker;
  };

  std::vector<int> variables_;
  JointVector start_;
  std::vector<std::vector<double>> endpoints_;
  std::vector<double> endpoint_margins_;  // m, beyond the padding, per endpoint
  TravelBound bound_;
  CollisionChecker checker_;     // padded by padding + spacing / 2
  std::vector<Level> finer_;     // padding + spacing / 4, / 8, ...: the advancement's steps
  CollisionChecker at_padding_;  // padded by padding alone
  CollisionChecker distance_;    // the world only, unpadded: clearances
  // Motions found clear already (a, b).
  std::vector<std::pair<std::vector<double>, std::vector<double>>> cleared_;
  double spacing_;
};

}  // namespace porthos::planning
