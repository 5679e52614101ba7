#pragma once
// Planning base motions for the differential drive. Two modes:
//   control: OMPL's kinodynamic planners (RRT, EST, KPIECE1, SST, PDST) over SE(2) with (v, omega)
//     controls, the unicycle model propagated by explicit Euler (default) or RK4, as the thesis
//     did by hand beside MoveIt;
//   dubins / reeds_shepp: a geometric planner in OMPL's Dubins (forward only) or Reeds-Shepp
//     space, shortcut, and read back as arcs and lines: short, smooth paths the drive follows
//     exactly.
// Either way the result is a path of states with the (v, omega) control held from each, checked
// with the robot's real footprint (BaseCollisionChecker).
//
// Like the arm: prepare_base_plan() validates and throws PlanRequestError at once;
// solve_base_plan() plans.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "porthos/planning/base_collision.hpp"
#include "porthos/planning/base_trajectory.hpp"
#include "porthos/planning/plan_request_error.hpp"
#include "porthos/planning/planners.hpp"

namespace porthos::planning {

struct BasePlanRequest {
  enum class Mode { control, dubins, reeds_shepp };
  Mode mode = Mode::control;
  Pose2D goal;
  std::optional<Pose2D> start;  // default: where the robot stands
  std::string planner;          // default: RRT (control), RRTConnect (geometric)
  PlannerParams params;
  double timeout = 30.0;  // s
  std::optional<std::uint64_t> seed;
  // The plane the base may use; default: the scene's walls when they enclose start and goal,
  // else start and goal with `margin` around them.
  std::optional<Bounds2D> bounds;
  double margin = 2.0;          // m
  double max_v = 1.0;           // m/s (controls in [0, max_v], or [-max_v, max_v] with reverse)
  double max_omega = 0.785398;  // rad/s (the thesis's pi/4)
  bool reverse = false;
  bool rk4 = false;                // integrate with RK4 instead of explicit Euler
  double integration_step = 0.01;  // s inside one propagation step
  double propagation_step = 0.05;  // s
  unsigned min_control_steps = 1;
  unsigned max_control_steps = 30;
  unsigned control_samples = 10;  // controls tried when steering towards a sample
  double turning_radius = 0.5;    // m, dubins / reeds_shepp, and the goal connection
  // Control mode: a state this close to the goal ends the search when a Dubins curve (Reeds-Shepp
  // with reverse) from it to the goal is collision-free; the path then ends exactly at the goal.
  // 0 disables it (the path ends anywhere within the tolerances).
  double connect_radius = 1.0;       // m
  double position_tolerance = 0.05;  // m
  double yaw_tolerance = 0.1;        // rad
  BaseCollisionOptions collision;
  BaseMotionLimits limits;  // for the trajectory
};

struct BasePlanResult {
  bool success = false;
  std::string error;
  std::string planner;
  std::string mode;                // control | dubins | reeds_shepp
  double planning_time = 0.0;      // s
  double simplify_time = 0.0;      // s (geometric modes)
  std::size_t states_sampled = 0;  // valid states in the planner's tree or graph
  std::size_t validity_checks = 0;
  std::vector<Pose2D> path;  // states; controls[i] leads from path[i] to path[i + 1]
  std::vector<BaseControl> controls;
  std::size_t path_states = 0;
  bool connected = false;            // the path's last controls are the goal connection
  double path_length = 0.0;          // m in the plane
  double path_duration = 0.0;        // s, the controls' durations summed
  Pose2D goal;                       // as requested
  double goal_position_error = 0.0;  // m, the path's end from the goal
  double goal_yaw_error = 0.0;       // rad
  Bounds2D bounds;
  BaseCollisionOptions collision;  // what the path was checked against
  BaseTrajectory trajectory;       // the path timed within the limits (for execution)
  std::vector<Pose2D> dense;       // the path every 0.05 s of its controls
  // The final correction from the path's end onto the goal (see closing_motion), checked like the
  // path: both are checked every centimetre and hundredth of a radian with the padding.
  std::vector<Pose2D> closing;
};

struct BasePlanProblem;
using BasePlanProblemPtr = std::shared_ptr<const BasePlanProblem>;

BasePlanProblemPtr prepare_base_plan(const PlanningScenePtr& scene, const BasePlanRequest& request);
BasePlanResult solve_base_plan(const BasePlanProblemPtr& problem,
                               const std::function<bool()>& cancelled = {});
BasePlanResult plan_base(const PlanningScenePtr& scene, const BasePlanRequest& request,
                         const std::function<bool()>& cancelled = {});

// Valid poses along a dense path from `from` on (used to stop an execution whose path became
// blocked): the index of the first invalid pose, or nullopt.
std::optional<std::size_t> first_invalid_pose(BaseCollisionChecker& checker,
                                              const std::vector<Pose2D>& dense, std::size_t from);

}  // namespace porthos::planning
