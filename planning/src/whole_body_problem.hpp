#pragma once
// The validated whole-body problem and the pieces the planner is made of (internal to planning/).

#include <memory>
#include <optional>
#include <vector>

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "porthos/planning/swept_path.hpp"
#include "porthos/planning/whole_body_planner.hpp"

namespace porthos::planning {

struct WholeBodyPlanProblem {
  PlanningScenePtr scene;
  WholeBodyPlanRequest request;  // planner name resolved
  std::vector<int> arm;          // the arm's variables
  WholeBodyConfiguration start;
  WholeBodyConfiguration goal;
  bool goal_known = true;  // false: a pose goal the arm cannot reach from where the base stands
  Bounds2D bounds;         // where the root may stand
  // m per unit of the steering's length: how far any point of the robot can move per metre
  // driven or per turn_weight of turning (with the arm's TravelBound, the final check's step).
  double base_reach = 1.0;
};

// The planner's checks pad the robot by half the final check's step more than asked, so the
// final check (every kWholeBodyCheckStep of travel, with the same padding) keeps the padding.
inline double checked_padding(double padding) { return padding + kWholeBodyCheckStep / 2.0; }

// Where the root may stand: the walls around start and goal, else both with the request's margin.
Bounds2D plane_bounds(const WholeBodyPlanProblem& problem);

// The root link standing at `pose` (the scene's root height kept, upright).
Isometry root_at(const PlanningScene& scene, const Pose2D& pose);

// SE(2) x R^n as 3 + n reals (x, y, theta, joints): turn-drive-turn steering for the base, the
// joints linear alongside; distance = the steering's length + arm_weight x the joints' norm.
class WholeBodySpace : public ompl::base::RealVectorStateSpace {
 public:
  WholeBodySpace(const WholeBodyPlanProblem& problem);
  double distance(const ompl::base::State* a, const ompl::base::State* b) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  void enforceBounds(ompl::base::State* state) const override;
  bool satisfiesBounds(const ompl::base::State* state) const override;
  double getMaximumExtent() const override;

  static WholeBodyConfiguration configuration(const ompl::base::State* state, std::size_t arm);
  static void set(ompl::base::State* state, const WholeBodyConfiguration& c);

 private:
  double turn_weight_;
  double arm_weight_;
};

// Validity of whole-body configurations: the base's shapes (without the arm) against the world
// with the OctoMap projected to the floor, and the arm (and what it holds) where the base puts
// it, in 3-D, against the world and the robot. Not thread-safe: one per thread, or behind a lock.
class WholeBodyChecker {
 public:
  WholeBodyChecker(const WholeBodyPlanProblem& problem, double arm_padding, double base_padding);
  // With the planner's paddings: the request's, plus half the final check's step.
  explicit WholeBodyChecker(const WholeBodyPlanProblem& problem);
  bool valid(const WholeBodyConfiguration& c);
  std::size_t checks() const { return arm_.checks(); }

 private:
  const WholeBodyPlanProblem& problem_;
  BaseCollisionChecker base_;
  CollisionChecker arm_;
  JointVector scratch_;
};

// IK of the pose goal with the root standing at `base`, solutions checked by `checker`: the goal
// configuration, or nullopt.
std::optional<WholeBodyConfiguration> pose_goal_at(const WholeBodyPlanProblem& problem,
                                                   WholeBodyChecker& checker, const Pose2D& base,
                                                   int attempts);

// The number of equal steps (by the steering's fraction) that keep every point of the robot
// within `step` m of travel between checks.
int check_steps(const WholeBodyPlanProblem& problem, const TravelBound& arm,
                const WholeBodyConfiguration& a, const WholeBodyConfiguration& b, double step);

// The configuration a fraction t of the way from a to b along the steering.
WholeBodyConfiguration between(const WholeBodyConfiguration& a, const WholeBodyConfiguration& b,
                               double t, double turn_weight);

// True when every motion of the path keeps the checker's padding, checked every
// kWholeBodyCheckStep of any point's travel.
bool clear_whole_body_path(const WholeBodyPlanProblem& problem, WholeBodyChecker& checker,
                           const std::vector<WholeBodyConfiguration>& path);

// Times the path (within the arm's joint limits and the drive's) and fills the result's arm
// trajectory, base plan, lengths and end effector path.
void time_whole_body_path(const WholeBodyPlanProblem& problem, WholeBodyPlanResult& result);

}  // namespace porthos::planning
