#include "porthos/planning/base_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SimpleDirectedControlSampler.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

#include "porthos/planning/dubins_space.hpp"
#include "porthos/planning/ompl_support.hpp"

namespace porthos::planning {

namespace ob = ompl::base;
namespace oc = ompl::control;
namespace og = ompl::geometric;

struct BasePlanProblem {
  PlanningScenePtr scene;
  BasePlanRequest request;  // planner and bounds resolved
  Pose2D start;
  // Used by one thread at a time: the validating thread, then the planning worker.
  std::shared_ptr<BaseCollisionChecker> checker;
};

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Pose2D pose_of(const ob::State* state) {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return {s->getX(), s->getY(), s->getYaw()};
}

void set_pose(ob::State* state, const Pose2D& pose) {
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setXY(pose.x, pose.y);
  // OMPL's SO(2) range is [-pi, pi).
  const double yaw = wrap_angle(pose.theta);
  s->setYaw(yaw >= M_PI ? yaw - 2 * M_PI : yaw);
}

bool inside(const Bounds2D& b, const Pose2D& p) {
  return p.x >= b.x_low && p.x <= b.x_high && p.y >= b.y_low && p.y <= b.y_high;
}

std::string describe(const Pose2D& p) {
  std::ostringstream out;
  out << "(" << p.x << ", " << p.y << ", " << p.theta << ")";
  return out.str();
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

// Unicycle model: x' = v cos(theta), y' = v sin(theta), theta' = omega, integrated in fixed
// sub-steps (explicit Euler as the thesis, or RK4).
class UnicyclePropagator : public oc::StatePropagator {
 public:
  UnicyclePropagator(const oc::SpaceInformationPtr& si, bool rk4, double step)
      : oc::StatePropagator(si), rk4_(rk4), step_(step) {}

  void propagate(const ob::State* from, const oc::Control* control, double duration,
                 ob::State* to) const override {
    const double* u = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    Pose2D p = pose_of(from);
    const int n = std::max(1, static_cast<int>(std::ceil(duration / step_ - 1e-9)));
    const double h = duration / n;
    for (int k = 0; k < n; ++k) p = rk4_ ? rk4(p, u[0], u[1], h) : euler(p, u[0], u[1], h);
    set_pose(to, p);
  }

 private:
  static Pose2D euler(const Pose2D& p, double v, double w, double h) {
    return {p.x + v * std::cos(p.theta) * h, p.y + v * std::sin(p.theta) * h, p.theta + w * h};
  }
  static Pose2D rk4(const Pose2D& p, double v, double w, double h) {
    // theta is linear in time, so only x and y need the four stages.
    const double t0 = p.theta, t1 = p.theta + w * h / 2, t2 = p.theta + w * h;
    const double c = (std::cos(t0) + 4 * std::cos(t1) + std::cos(t2)) / 6;
    const double s = (std::sin(t0) + 4 * std::sin(t1) + std::sin(t2)) / 6;
    return {p.x + v * c * h, p.y + v * s * h, t2};
  }
  bool rk4_;
  double step_;
};

// The controls that drive one Dubins or Reeds-Shepp curve from `from`: arcs at the speed the
// yaw-rate limit allows on the turning radius, lines at full speed.
void append_curve_controls(const ob::SE2StateSpace& space, const BasePlanRequest& r,
                           bool reeds_shepp, const ob::State* from, const ob::State* to,
                           std::vector<BaseControl>& out) {
  const double rho = r.turning_radius;
  const double arc_speed = std::min(r.max_v, r.max_omega * rho);
  auto add = [&](int turn, double length) {  // turn: +1 left, -1 right, 0 straight; length / rho
    if (std::abs(length) < 1e-9) return;
    const double distance = std::abs(length) * rho;
    const double direction = length < 0 ? -1.0 : 1.0;
    const double v = turn == 0 ? r.max_v : arc_speed;
    // Reversing along a left arc turns the heading clockwise: omega follows v's sign.
    out.push_back({{direction * v, turn * direction * v / rho}, distance / v});
  };
  if (!reeds_shepp) {
    const auto& dubins = static_cast<const SafeDubinsStateSpace&>(space);
    const auto curve = dubins.curve(from, to);
    for (int k = 0; k < 3; ++k) {
      const int turn = curve.type_[k] == ob::DubinsStateSpace::DUBINS_LEFT    ? 1
                       : curve.type_[k] == ob::DubinsStateSpace::DUBINS_RIGHT ? -1
                                                                              : 0;
      add(turn, curve.length_[k]);
    }
  } else {
    const auto& rs = static_cast<const ob::ReedsSheppStateSpace&>(space);
    const auto curve = rs.reedsShepp(from, to);
    for (int k = 0; k < 5; ++k) {
      if (curve.type_[k] == ob::ReedsSheppStateSpace::RS_NOP) break;
      const int turn = curve.type_[k] == ob::ReedsSheppStateSpace::RS_LEFT    ? 1
                       : curve.type_[k] == ob::ReedsSheppStateSpace::RS_RIGHT ? -1
                                                                              : 0;
      add(turn, curve.length_[k]);
    }
  }
}

// Within `position` m and `yaw` rad of the goal; distances are scaled so the threshold is
// `position` (planners use them to rank approximate solutions). With a `connector` space (Dubins,
// or Reeds-Shepp when reversing is allowed) a state within `connect_radius` also satisfies the
// goal when the connector's curve from it to the goal is collision-free: the path then ends
// exactly at the goal along that curve, instead of hoping random controls land in a small region.
class PoseGoalRegion : public ob::GoalSampleableRegion {
 public:
  PoseGoalRegion(const ob::SpaceInformationPtr& si, Pose2D goal, double position, double yaw)
      : ob::GoalSampleableRegion(si), goal_(goal), position_(position), yaw_(yaw) {
    setThreshold(position);
  }
  void connect_with(std::shared_ptr<ob::SE2StateSpace> connector, double radius) {
    connector_ = std::move(connector);
    radius_ = radius;
    goal_state_ = std::make_unique<ob::ScopedState<>>(si_->getStateSpace());
    set_pose(goal_state_->get(), goal_);
  }
  double distanceGoal(const ob::State* state) const override {
    const Pose2D p = pose_of(state);
    const double d = std::hypot(p.x - goal_.x, p.y - goal_.y);
    const double a = std::abs(wrap_angle(p.theta - goal_.theta));
    return position_ * std::max(d / position_, a / yaw_);
  }
  bool isSatisfied(const ob::State* state, double* distance) const override {
    const double d = distanceGoal(state);
    if (distance != nullptr) *distance = d;
    return d <= threshold_ || connects(state);
  }
  // True when `state` is reached by the connector rather than inside the tolerance region.
  bool needs_connection(const ob::State* state) const { return distanceGoal(state) > threshold_; }
  const ob::State* goal_state() const { return goal_state_->get(); }
  const ob::SE2StateSpace* connector() const { return connector_.get(); }
  void sampleGoal(ob::State* state) const override { set_pose(state, goal_); }
  unsigned int maxSampleCount() const override { return 1; }

 private:
  bool connects(const ob::State* state) const {
    if (!connector_) return false;
    const Pose2D p = pose_of(state);
    if (std::hypot(p.x - goal_.x, p.y - goal_.y) > radius_) return false;
    const double length = connector_->distance(state, goal_state());
    // A curve much longer than the gap loops round: let the planner come closer instead.
    if (length > 2.5 * radius_) return false;
    const int n = std::max(1, static_cast<int>(std::ceil(length / kConnectStep)));
    ob::ScopedState<> scratch(si_->getStateSpace());
    for (int k = 1; k <= n; ++k) {
      connector_->interpolate(state, goal_state(), static_cast<double>(k) / n, scratch.get());
      if (!si_->isValid(scratch.get())) return false;
    }
    return true;
  }

  static constexpr double kConnectStep = 0.02;  // m between checks along the curve
  Pose2D goal_;
  double position_;
  double yaw_;
  std::shared_ptr<ob::SE2StateSpace> connector_;
  double radius_ = 0.0;
  std::unique_ptr<ob::ScopedState<>> goal_state_;
};

class FootprintValidity : public ob::StateValidityChecker {
 public:
  FootprintValidity(const ob::SpaceInformationPtr& si,
                    std::shared_ptr<BaseCollisionChecker> checker, Bounds2D bounds)
      : ob::StateValidityChecker(si), checker_(std::move(checker)), bounds_(bounds) {}
  bool isValid(const ob::State* state) const override {
    const Pose2D p = pose_of(state);
    return inside(bounds_, p) && checker_->valid(p);
  }

 private:
  std::shared_ptr<BaseCollisionChecker> checker_;
  Bounds2D bounds_;
};

std::shared_ptr<ob::SE2StateSpace> make_space(const BasePlanRequest& r) {
  std::shared_ptr<ob::SE2StateSpace> space;
  switch (r.mode) {
    case BasePlanRequest::Mode::control:
      space = std::make_shared<ob::SE2StateSpace>();
      break;
    case BasePlanRequest::Mode::dubins:
      space = std::make_shared<SafeDubinsStateSpace>(r.turning_radius);
      break;
    case BasePlanRequest::Mode::reeds_shepp:
      space = std::make_shared<ob::ReedsSheppStateSpace>(r.turning_radius);
      break;
  }
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, r.bounds->x_low);
  bounds.setHigh(0, r.bounds->x_high);
  bounds.setLow(1, r.bounds->y_low);
  bounds.setHigh(1, r.bounds->y_high);
  space->setBounds(bounds);
  return space;
}

oc::SpaceInformationPtr control_space_information(const BasePlanProblem& problem) {
  const auto& r = problem.request;
  auto space = make_space(r);
  auto controls = std::make_shared<oc::RealVectorControlSpace>(space, 2);
  ob::RealVectorBounds cb(2);
  cb.setLow(0, r.reverse ? -r.max_v : 0.0);
  cb.setHigh(0, r.max_v);
  cb.setLow(1, -r.max_omega);
  cb.setHigh(1, r.max_omega);
  controls->setBounds(cb);
  auto si = std::make_shared<oc::SpaceInformation>(space, controls);
  si->setStatePropagator(std::make_shared<UnicyclePropagator>(si, r.rk4, r.integration_step));
  si->setStateValidityChecker(std::make_shared<FootprintValidity>(si, problem.checker, *r.bounds));
  // Steering towards a sample picks the best of `control_samples` random controls (OMPL's
  // default of one makes reaching a small goal region a matter of luck).
  const unsigned k = r.control_samples;
  si->setDirectedControlSamplerAllocator([k](const oc::SpaceInformation* info) {
    return std::make_shared<oc::SimpleDirectedControlSampler>(info, k);
  });
  si->setPropagationStepSize(r.propagation_step);
  si->setMinMaxControlDuration(r.min_control_steps, r.max_control_steps);
  si->setup();
  return si;
}

ob::SpaceInformationPtr geometric_space_information(const BasePlanProblem& problem) {
  const auto& r = problem.request;
  auto space = make_space(r);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<FootprintValidity>(si, problem.checker, *r.bounds));
  // Every 2 cm along a motion (OMPL counts in fractions of the space's extent).
  si->setStateValidityCheckingResolution(0.02 / space->getMaximumExtent());
  si->setup();
  return si;
}

// First solution wins (SST, RRTstar and friends otherwise refine until the timeout).
std::shared_ptr<PoseGoalRegion> add_goal(const ob::ProblemDefinitionPtr& pdef,
                                         const ob::SpaceInformationPtr& si,
                                         const BasePlanProblem& problem) {
  const auto& r = problem.request;
  ob::ScopedState<> start(si->getStateSpace());
  set_pose(start.get(), problem.start);
  pdef->addStartState(start);
  auto goal = std::make_shared<PoseGoalRegion>(si, r.goal, r.position_tolerance, r.yaw_tolerance);
  pdef->setGoal(goal);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
  pdef->setOptimizationObjective(objective);
  return goal;
}

std::size_t graph_states(const ob::PlannerPtr& planner) {
  ob::PlannerData data(planner->getSpaceInformation());
  planner->getPlannerData(data);
  return data.numVertices();
}

// The planner checked states a propagation step (or 2 cm of SE(2) distance) apart, which lets a
// path cut a corner between them: the path is checked again every 1 cm and 0.01 rad (at most),
// and so is the final correction onto the goal. A path that fails is not returned.
void recheck_finely(const BasePlanProblem& problem, BasePlanResult& result) {
  const auto& r = problem.request;
  const double step = std::min(0.01 / std::max(r.max_v, 1e-3), 0.01 / std::max(r.max_omega, 1e-3));
  auto& checker = *problem.checker;
  const auto report = [&](const std::vector<Pose2D>& poses, const char* what) {
    const auto bad = first_invalid_pose(checker, poses, 0);
    if (!bad) return true;
    const Pose2D& p = poses[*bad];
    std::ostringstream why;
    why << what << " comes within the padding of " << joined(checker.contacts(p)) << " at "
        << describe(p) << " between the states the planner checked; plan again (another seed, "
        << "or a shorter propagation_step)";
    result.success = false;
    result.error = why.str();
    return false;
  };
  if (!report(dense_path(result.path, result.controls, step), "the path")) return;
  report(result.closing, "the final correction onto the goal");
}

void finish_result(const BasePlanProblem& problem, BasePlanResult& result) {
  const auto& r = problem.request;
  result.path_states = result.path.size();
  result.path_duration = 0.0;
  for (const auto& c : result.controls) result.path_duration += c.duration;
  result.dense = dense_path(result.path, result.controls, 0.05);
  result.path_length = path_length(result.dense);
  if (!result.path.empty()) {
    const Pose2D& end = result.path.back();
    result.goal_position_error = std::hypot(end.x - r.goal.x, end.y - r.goal.y);
    result.goal_yaw_error = std::abs(wrap_angle(end.theta - r.goal.theta));
  }
  result.trajectory = time_parameterize(result.dense, r.limits);
  result.closing = closing_motion(result.path.empty() ? problem.start : result.path.back(), r.goal);
  recheck_finely(problem, result);
}

// Runs `planner` on `pdef`, recording its time and graph size into `result`.
ob::PlannerStatus run_planner(const ob::PlannerPtr& planner, const ob::ProblemDefinitionPtr& pdef,
                              const ob::PlannerTerminationCondition& stop, BasePlanResult& result) {
  planner->setProblemDefinition(pdef);
  planner->setup();
  const auto started = Clock::now();
  const auto status = planner->solve(stop);
  result.planning_time = seconds_since(started);
  result.states_sampled = graph_states(planner);
  return status;
}

void solve_control(const BasePlanProblem& problem, const ob::PlannerTerminationCondition& stop,
                   BasePlanResult& result) {
  const auto& r = problem.request;
  const auto si = control_space_information(problem);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  const auto goal = add_goal(pdef, si, problem);
  if (r.connect_radius > 0.0) {
    std::shared_ptr<ob::SE2StateSpace> connector;
    if (r.reverse)
      connector = std::make_shared<ob::ReedsSheppStateSpace>(r.turning_radius);
    else
      connector = std::make_shared<SafeDubinsStateSpace>(r.turning_radius);
    goal->connect_with(connector, r.connect_radius);
  }
  const auto status =
      run_planner(make_control_planner(r.planner, si, r.params), pdef, stop, result);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    std::ostringstream why;
    why << "no path within the goal tolerance found in " << result.planning_time << " s";
    if (status == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
      why << " (closest state " << pdef->getSolutionDifference() << " from the goal region)";
    }
    result.error = why.str();
    return;
  }
  auto& path = static_cast<oc::PathControl&>(*pdef->getSolutionPath());
  for (std::size_t k = 0; k < path.getStateCount(); ++k)
    result.path.push_back(pose_of(path.getState(k)));
  for (std::size_t k = 0; k < path.getControlCount(); ++k) {
    const double* u = path.getControl(k)->as<oc::RealVectorControlSpace::ControlType>()->values;
    result.controls.push_back({{u[0], u[1]}, path.getControlDuration(k)});
  }
  const ob::State* end = path.getState(path.getStateCount() - 1);
  if (goal->connector() != nullptr && goal->needs_connection(end)) {
    std::vector<BaseControl> curve;
    append_curve_controls(*goal->connector(), r, r.reverse, end, goal->goal_state(), curve);
    for (const auto& c : curve) {
      result.controls.push_back(c);
      result.path.push_back(integrate_twist(result.path.back(), c.twist, c.duration));
    }
    result.connected = true;
  }
  result.success = true;
}

void solve_geometric(const BasePlanProblem& problem, const ob::PlannerTerminationCondition& stop,
                     BasePlanResult& result) {
  const auto& r = problem.request;
  const auto si = geometric_space_information(problem);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  add_goal(pdef, si, problem);
  const auto status =
      run_planner(make_geometric_planner(r.planner, si, r.params), pdef, stop, result);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    std::ostringstream why;
    why << "no path found in " << result.planning_time << " s";
    result.error = why.str();
    return;
  }
  auto path = *pdef->getSolutionPath()->as<og::PathGeometric>();
  const auto simplify_started = Clock::now();
  og::PathSimplifier simplifier(si);
  simplifier.reduceVertices(path);
  simplifier.shortcutPath(path);
  simplifier.collapseCloseVertices(path);
  result.simplify_time = seconds_since(simplify_started);
  if (!path.check()) {
    result.error = "the simplified path collides";
    return;
  }
  const auto& space = static_cast<const ob::SE2StateSpace&>(*si->getStateSpace());
  for (std::size_t k = 0; k + 1 < path.getStateCount(); ++k) {
    append_curve_controls(space, r, r.mode == BasePlanRequest::Mode::reeds_shepp, path.getState(k),
                          path.getState(k + 1), result.controls);
  }
  // Path states at each control's start, the curves integrated exactly from the start.
  result.path.push_back(problem.start);
  for (const auto& c : result.controls) {
    result.path.push_back(integrate_twist(result.path.back(), c.twist, c.duration));
  }
  result.success = true;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw PlanRequestError(ErrorCode::invalid_value, what);
}

}  // namespace

namespace {

// The planner's name and the request's numbers: what needs no geometry.
void check_base_request(BasePlanRequest& r) {
  const bool control = r.mode == BasePlanRequest::Mode::control;
  if (r.planner.empty()) r.planner = control ? "RRT" : "RRTConnect";
  const auto& names = control ? kinodynamic_planner_names() : geometric_planner_names();
  r.planner = canonical_planner_name(r.planner, names);
  if (std::find(names.begin(), names.end(), r.planner) == names.end()) {
    throw PlanRequestError(ErrorCode::unknown_planner,
                           "unknown " + std::string(control ? "control" : "geometric") +
                               " planner '" + r.planner + "' (" + joined(names) + ")");
  }
  require(
      r.timeout > 0.0 && r.timeout <= kMaxPlanningTimeout,
      "timeout must be in (0, " + std::to_string(static_cast<int>(kMaxPlanningTimeout)) + "] s");
  require(r.max_v > 0.0 && r.max_omega > 0.0, "max_v and max_omega must be > 0");
  require(r.propagation_step > 0.0 && r.propagation_step <= 1.0,
          "propagation_step must be in (0, 1] s");
  require(r.integration_step > 0.0 && r.integration_step <= r.propagation_step,
          "integration_step must be in (0, propagation_step]");
  require(r.min_control_steps >= 1 && r.min_control_steps <= r.max_control_steps,
          "control steps need 1 <= min_control_steps <= max_control_steps");
  require(r.turning_radius > 0.0, "turning_radius must be > 0");
  require(r.control_samples >= 1 && r.control_samples <= 1000,
          "control_samples must be in [1, 1000]");
  require(r.position_tolerance > 0.0 && r.yaw_tolerance > 0.0, "goal tolerances must be > 0");
  require(r.margin >= 0.0, "margin must be >= 0");
  require(r.connect_radius >= 0.0 && r.connect_radius <= 10.0,
          "connect_radius must be in [0, 10] m");
  require(r.limits.max_accel > 0.0 && r.limits.max_alpha > 0.0, "acceleration limits must be > 0");
  if (r.mode == BasePlanRequest::Mode::dubins && r.reverse) {
    throw PlanRequestError(ErrorCode::invalid_value,
                           "dubins paths drive forward only: use reeds_shepp");
  }
  if (r.mode == BasePlanRequest::Mode::reeds_shepp && !r.reverse) {
    throw PlanRequestError(ErrorCode::invalid_value, "reeds_shepp paths reverse: set reverse true");
  }
}

// The plane the base may use: as requested, the scene's walls when they enclose start and goal,
// or start and goal with the margin around them.
void choose_bounds(BasePlanProblem& problem) {
  auto& r = problem.request;
  const auto walls = problem.checker->world_extent();
  if (r.bounds) {
    if (!(r.bounds->x_low < r.bounds->x_high) || !(r.bounds->y_low < r.bounds->y_high)) {
      throw PlanRequestError(ErrorCode::invalid_bounds, "bounds need low < high in x and y");
    }
  } else if (walls && inside(*walls, problem.start) && inside(*walls, r.goal)) {
    r.bounds = walls;
  } else {
    r.bounds = Bounds2D{std::min(problem.start.x, r.goal.x) - r.margin,
                        std::max(problem.start.x, r.goal.x) + r.margin,
                        std::min(problem.start.y, r.goal.y) - r.margin,
                        std::max(problem.start.y, r.goal.y) + r.margin};
  }
  if (!inside(*r.bounds, problem.start)) {
    throw PlanRequestError(ErrorCode::start_out_of_bounds,
                           "the start " + describe(problem.start) + " is outside the bounds");
  }
  if (!inside(*r.bounds, r.goal)) {
    throw PlanRequestError(ErrorCode::goal_out_of_bounds,
                           "the goal " + describe(r.goal) + " is outside the bounds");
  }
}

// Parameters are tried on a throwaway planner, so a typo fails now. Only when there are any:
// making a planner draws seeds from OMPL's global generator, which a seeded run owns (the shared
// lock keeps this out of such a run).
void check_planner_params(const BasePlanProblem& problem) {
  const auto& r = problem.request;
  if (r.params.empty()) return;
  OmplRun run(std::nullopt);
  try {
    if (r.mode == BasePlanRequest::Mode::control) {
      make_control_planner(r.planner, control_space_information(problem), r.params);
    } else {
      make_geometric_planner(r.planner, std::make_shared<ob::SpaceInformation>(make_space(r)),
                             r.params);
    }
  } catch (const std::invalid_argument& error) {
    throw PlanRequestError(ErrorCode::invalid_parameter, error.what());
  }
}

void check_start_and_goal(const BasePlanProblem& problem) {
  auto& checker = *problem.checker;
  if (!checker.valid(problem.start)) {
    throw PlanRequestError(ErrorCode::start_in_collision,
                           "the base collides where it starts " + describe(problem.start) +
                               " with " + joined(checker.contacts(problem.start)));
  }
  const auto& goal = problem.request.goal;
  if (!checker.valid(goal)) {
    throw PlanRequestError(ErrorCode::goal_in_collision, "the base would collide at the goal " +
                                                             describe(goal) + " with " +
                                                             joined(checker.contacts(goal)));
  }
}

}  // namespace

BasePlanProblemPtr prepare_base_plan(const PlanningScenePtr& scene,
                                     const BasePlanRequest& request) {
  auto problem = std::make_shared<BasePlanProblem>();
  problem->scene = scene;
  problem->request = request;
  check_base_request(problem->request);
  problem->start = problem->request.start.value_or(base_pose_2d(*scene));
  problem->checker = std::make_shared<BaseCollisionChecker>(scene, problem->request.collision);
  choose_bounds(*problem);
  check_planner_params(*problem);
  check_start_and_goal(*problem);
  return problem;
}

BasePlanResult solve_base_plan(const BasePlanProblemPtr& problem,
                               const std::function<bool()>& cancelled) {
  const auto& r = problem->request;
  BasePlanResult result;
  result.planner = r.planner;
  result.mode = r.mode == BasePlanRequest::Mode::control  ? "control"
                : r.mode == BasePlanRequest::Mode::dubins ? "dubins"
                                                          : "reeds_shepp";
  result.goal = r.goal;
  result.bounds = *r.bounds;
  result.collision = r.collision;
  OmplRun run(r.seed, cancelled);
  if (!run.acquired()) {
    result.error = "canceled";
    return result;
  }
  const auto checks_before = problem->checker->checks();
  const auto stop = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(r.timeout),
      ob::PlannerTerminationCondition([&] { return cancelled && cancelled(); }));
  if (r.mode == BasePlanRequest::Mode::control) {
    solve_control(*problem, stop, result);
  } else {
    solve_geometric(*problem, stop, result);
  }
  result.validity_checks = problem->checker->checks() - checks_before;
  if (result.success) finish_result(*problem, result);
  return result;
}

BasePlanResult plan_base(const PlanningScenePtr& scene, const BasePlanRequest& request,
                         const std::function<bool()>& cancelled) {
  return solve_base_plan(prepare_base_plan(scene, request), cancelled);
}

std::optional<std::size_t> first_invalid_pose(BaseCollisionChecker& checker,
                                              const std::vector<Pose2D>& dense, std::size_t from) {
  for (std::size_t k = from; k < dense.size(); ++k) {
    if (!checker.valid(dense[k])) return k;
  }
  return std::nullopt;
}

}  // namespace porthos::planning
