#include "porthos/planning/arm_planner.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include <ompl/base/ConstrainedSpaceInformation.h>
#include <ompl/base/Constraint.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/constraint/ProjectedStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>

#include "porthos/planning/ik.hpp"
#include "porthos/planning/ompl_support.hpp"

namespace porthos::planning {

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct ArmPlanProblem {
  PlanningScenePtr scene;
  ArmPlanRequest request;
  std::vector<int> variables;
  JointVector start;               // full vector
  std::vector<JointVector> goals;  // full vectors
};

namespace {

constexpr double kLimitSlack = 0.02;  // rad: measured joints may sit a little past a limit
constexpr double kMaxTimeout = 300.0;
constexpr double kBlendRadius = 0.15;  // rad, joint-space distance of a corner blend

std::string describe(const std::vector<Contact>& contacts) {
  std::ostringstream out;
  for (std::size_t i = 0; i < contacts.size() && i < 4; ++i) {
    out << (i ? ", " : "") << contacts[i].first << " / " << contacts[i].second;
  }
  return out.str();
}

CollisionOptions collision_options(const ArmPlanRequest& request, const std::vector<int>& vars) {
  CollisionOptions options = request.collision;
  options.moving_variables = vars;
  return options;
}

// The end effector's orientation error against the constraint, in the target's axes.
Eigen::Vector3d orientation_deviation(const RobotModel& robot, const Isometry& base,
                                      const JointVector& q, const OrientationConstraint& c) {
  const Eigen::Matrix3d actual = (base * link_pose(robot, q, robot.end_effector())).linear();
  const Eigen::Matrix3d target = c.orientation.toRotationMatrix();
  return target.transpose() * rotation_error(actual, target);
}

bool satisfies(const Eigen::Vector3d& deviation, const OrientationConstraint& c) {
  return (deviation.array().abs() <= c.tolerance.array() + 1e-9).all();
}

// OMPL constraint: the orientation error, zero on the manifold; satisfied within the smallest
// per-axis tolerance (a ball inside the tolerance box).
class OrientationManifold : public ob::Constraint {
 public:
  OrientationManifold(const ArmPlanProblem& problem, const OrientationConstraint& c)
      : ob::Constraint(static_cast<unsigned>(problem.variables.size()), 3, c.tolerance.minCoeff()),
        problem_(problem), constraint_(c) {}

  void function(const Eigen::Ref<const Eigen::VectorXd>& x,
                Eigen::Ref<Eigen::VectorXd> out) const override {
    JointVector q = problem_.start;
    for (std::size_t k = 0; k < problem_.variables.size(); ++k) q[problem_.variables[k]] = x[k];
    out = orientation_deviation(*problem_.scene->robot, problem_.scene->base_pose, q, constraint_);
  }

 private:
  const ArmPlanProblem& problem_;
  OrientationConstraint constraint_;
};

JointVector full_vector(const JointVector& base, const std::vector<int>& vars, const double* x) {
  JointVector q = base;
  for (std::size_t k = 0; k < vars.size(); ++k) q[vars[k]] = x[k];
  return q;
}

}  // namespace

ArmPlanProblemPtr prepare_arm_plan(const PlanningScenePtr& scene, const ArmPlanRequest& request) {
  auto problem = std::make_shared<ArmPlanProblem>();
  problem->scene = scene;
  problem->request = request;
  const auto& robot = *scene->robot;
  if (!robot.groups().count(request.group)) {
    throw PlanRequestError(ErrorCode::unknown_group, "unknown group '" + request.group + "'");
  }
  problem->variables = robot.group(request.group);
  const auto& vars = problem->variables;
  if (!(request.timeout > 0.0 && request.timeout <= kMaxTimeout)) {
    throw PlanRequestError(ErrorCode::out_of_range, "timeout must be in (0, 300] s");
  }
  if (request.simplify != "full" && request.simplify != "shortcut" && request.simplify != "none") {
    throw PlanRequestError(ErrorCode::invalid_value, "simplify must be 'full', 'shortcut' or 'none'");
  }
  if (!(request.velocity_scale > 0.0 && request.velocity_scale <= 1.0) ||
      !(request.acceleration_scale > 0.0 && request.acceleration_scale <= 1.0)) {
    throw PlanRequestError(ErrorCode::out_of_range, "velocity and acceleration scales must be in (0, 1]");
  }
  {  // the planner and its parameters, on a throw-away space
    auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(vars.size()));
    ob::RealVectorBounds bounds(static_cast<unsigned>(vars.size()));
    bounds.setLow(-1);
    bounds.setHigh(1);
    space->setBounds(bounds);
    try {
      make_geometric_planner(request.planner, std::make_shared<ob::SpaceInformation>(space),
                             request.params);
    } catch (const std::invalid_argument& error) {
      const bool unknown = std::string(error.what()).starts_with("unknown planner");
      throw PlanRequestError(unknown ? ErrorCode::unknown_planner : ErrorCode::invalid_parameter, error.what());
    }
  }

  // OMPL 1.5's BiTRRT can loop forever in connectTrees on a constrained (projected) space: its
  // extension keeps "advancing" without getting closer and never polls the termination
  // condition, so neither the timeout nor a cancel would free the worker (seen in table_can).
  if (request.path_constraint && request.planner == "BiTRRT") {
    throw PlanRequestError(ErrorCode::unsupported_planner,
                           "BiTRRT cannot be stopped reliably on a path-constrained problem; use "
                           "RRTConnect, RRT, PRM, KPIECE1 or EST");
  }

  // Start: the current state, nudged into the limits when it sits just past one.
  problem->start = scene->current;
  for (int v : vars) {
    const auto& variable = robot.variables()[v];
    double& value = problem->start[v];
    if (value < variable.limits.lower - kLimitSlack || value > variable.limits.upper + kLimitSlack) {
      throw PlanRequestError(ErrorCode::start_out_of_limits, "start: joint '" + variable.name +
                                                        "' is outside its limits");
    }
    value = std::clamp(value, variable.limits.lower, variable.limits.upper);
  }
  CollisionChecker checker(scene, collision_options(request, vars));
  if (!checker.valid(problem->start)) {
    throw PlanRequestError(ErrorCode::start_in_collision,
                           "the start state is in collision: " + describe(checker.contacts(problem->start)));
  }
  const auto& constraint = request.path_constraint;
  if (constraint &&
      !satisfies(orientation_deviation(robot, scene->base_pose, problem->start, *constraint),
                 *constraint)) {
    throw PlanRequestError(ErrorCode::start_violates_constraint,
                           "the start state's gripper orientation is outside the path constraint");
  }

  if (const auto* joints = std::get_if<JointGoal>(&request.goal)) {
    if (joints->positions.size() != vars.size()) {
      throw PlanRequestError(ErrorCode::invalid_goal, "the joint goal needs one value per group joint");
    }
    JointVector goal = problem->start;
    for (std::size_t k = 0; k < vars.size(); ++k) {
      const auto& variable = robot.variables()[vars[k]];
      const double value = joints->positions[k];
      if (!std::isfinite(value) || value < variable.limits.lower || value > variable.limits.upper) {
        throw PlanRequestError(ErrorCode::out_of_range, "goal: joint '" + variable.name +
                                                   "' is outside its limits");
      }
      goal[vars[k]] = value;
    }
    if (!checker.valid(goal)) {
      throw PlanRequestError(ErrorCode::goal_in_collision,
                             "the goal state is in collision: " + describe(checker.contacts(goal)));
    }
    if (constraint &&
        !satisfies(orientation_deviation(robot, scene->base_pose, goal, *constraint), *constraint)) {
      throw PlanRequestError(ErrorCode::goal_violates_constraint,
                             "the goal's gripper orientation is outside the path constraint");
    }
    problem->goals.push_back(goal);
  } else {
    const auto& pose = std::get<PoseGoal>(request.goal);
    IkRequest ik;
    ik.target = pose.target;
    ik.position_tolerance = pose.position_tolerance;
    ik.orientation_tolerance = pose.orientation_tolerance;
    ik.orientation = pose.orientation;
    ik.max_solutions = std::max(1, request.goal_samples);
    ik.timeout = 0.3;
    ik.seed = request.seed.value_or(1);
    ik.accept = [&](const JointVector& q) {
      if (constraint &&
          !satisfies(orientation_deviation(robot, scene->base_pose, q, *constraint), *constraint)) {
        return false;
      }
      return checker.valid(q);
    };
    auto solved = solve_ik(robot, vars, problem->start, ik);
    if (solved.solutions.empty()) {
      if (solved.rejected > 0) {
        throw PlanRequestError(ErrorCode::goal_in_collision,
                               "the goal pose is reachable only in collision" +
                                   std::string(constraint ? " or outside the path constraint" : ""));
      }
      std::ostringstream message;
      message << "the goal pose is unreachable (closest: " << solved.position_error * 1000
              << " mm, " << solved.orientation_error << " rad off after " << solved.attempts
              << " IK attempts)";
      throw PlanRequestError(ErrorCode::goal_unreachable, message.str());
    }
    problem->goals = std::move(solved.solutions);
  }
  return problem;
}

namespace {

// One planning attempt with motion checks `refinement` times finer than the request's
// resolution (and, on the constraint manifold, than OMPL's default step along it).
ArmPlanResult solve_once(const ArmPlanProblemPtr& problem, double refinement, double timeout,
                         const std::function<bool()>& cancelled) {
  const auto& scene = *problem->scene;
  const auto& robot = *scene.robot;
  const auto& request = problem->request;
  const auto& vars = problem->variables;
  const unsigned dim = static_cast<unsigned>(vars.size());
  const double resolution = request.resolution / refinement;

  ArmPlanResult result;
  result.planner = request.planner;
  result.variables = vars;
  for (int v : vars) result.joint_names.push_back(robot.variables()[v].name);

  OmplRun run(request.seed);
  auto joint_space = std::make_shared<ob::RealVectorStateSpace>(dim);
  ob::RealVectorBounds bounds(dim);
  for (unsigned k = 0; k < dim; ++k) {
    bounds.setLow(k, robot.variables()[vars[k]].limits.lower);
    bounds.setHigh(k, robot.variables()[vars[k]].limits.upper);
  }
  joint_space->setBounds(bounds);

  std::shared_ptr<ob::ProjectedStateSpace> manifold;
  ob::SpaceInformationPtr si;
  if (request.path_constraint) {
    auto constraint = std::make_shared<OrientationManifold>(*problem, *request.path_constraint);
    manifold = std::make_shared<ob::ProjectedStateSpace>(joint_space, constraint);
    manifold->setDelta(ompl::magic::CONSTRAINED_STATE_SPACE_DELTA / refinement);
    si = std::make_shared<ob::ConstrainedSpaceInformation>(manifold);
  } else {
    si = std::make_shared<ob::SpaceInformation>(joint_space);
  }
  // The joint values of a state of either space.
  const auto values = [&](const ob::State* state) -> const double* {
    if (manifold) return state->as<ob::ConstrainedStateSpace::StateType>()->data();
    return state->as<ob::RealVectorStateSpace::StateType>()->values;
  };
  const auto set_values = [&](ob::State* state, const JointVector& q) {
    for (unsigned k = 0; k < dim; ++k) {
      if (manifold) {
        (*state->as<ob::ConstrainedStateSpace::StateType>())[k] = q[vars[k]];
      } else {
        state->as<ob::RealVectorStateSpace::StateType>()->values[k] = q[vars[k]];
      }
    }
  };

  auto checker = std::make_shared<CollisionChecker>(problem->scene,
                                                    collision_options(request, vars));
  JointVector scratch = problem->start;  // the full vector checked, reused (this thread only)
  si->setStateValidityChecker([&](const ob::State* state) {
    if (!si->satisfiesBounds(state)) return false;
    const double* x = values(state);
    for (unsigned k = 0; k < dim; ++k) scratch[vars[k]] = x[k];
    return checker->valid(scratch);
  });
  si->setStateValidityCheckingResolution(resolution);
  og::SimpleSetup setup(si);
  ob::ScopedState<> start(si->getStateSpace());
  set_values(start.get(), problem->start);
  setup.setStartState(start);
  auto goals = std::make_shared<ob::GoalStates>(si);
  for (const auto& goal : problem->goals) {
    ob::ScopedState<> state(si->getStateSpace());
    set_values(state.get(), goal);
    goals->addState(state);
  }
  setup.setGoal(goals);
  setup.setPlanner(make_geometric_planner(request.planner, si, request.params));

  const auto stop = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(timeout),
      ob::PlannerTerminationCondition([&] { return cancelled && cancelled(); }));
  const ob::PlannerStatus status = setup.solve(stop);
  result.planning_time = setup.getLastPlanComputationTime();
  ob::PlannerData data(si);
  setup.getPlannerData(data);
  result.states_sampled = data.numVertices();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    result.validity_checks = checker->checks();
    result.error = cancelled && cancelled() ? "canceled"
                   : status == ob::PlannerStatus::APPROXIMATE_SOLUTION
                       ? "only an approximate solution was found within the timeout"
                       : "no solution found within the timeout (" + status.asString() + ")";
    return result;
  }

  const og::PathGeometric& planned = setup.getSolutionPath();
  // Post-processing is checked against the real geometry (no padding), finer than the planner
  // checks: the planner's padding is the margin for what its coarser checks cannot see.
  CollisionOptions exact_options = collision_options(request, vars);
  exact_options.padding = 0.0;
  CollisionChecker exact(problem->scene, exact_options);
  const double step = request.validation_step;
  const auto clear_motion = [&](const std::vector<double>& a, const std::vector<double>& b) {
    const int pieces = std::max(1, static_cast<int>(std::ceil(path_length({a, b}) / step)));
    std::vector<double> q(dim);
    for (int k = 1; k <= pieces; ++k) {
      for (unsigned j = 0; j < dim; ++j) q[j] = a[j] + (b[j] - a[j]) * k / pieces;
      if (!exact.valid(full_vector(problem->start, vars, q.data()))) return false;
    }
    return true;
  };
  const auto clear_path = [&](const std::vector<std::vector<double>>& p) {
    for (std::size_t i = 1; i < p.size(); ++i) {
      if (!clear_motion(p[i - 1], p[i])) return false;
    }
    return true;
  };

  const auto simplify_start = std::chrono::steady_clock::now();
  og::PathSimplifier simplifier(si, goals);
  const auto simplify_stop = ob::timedPlannerTerminationCondition(request.simplify_timeout);
  // Simplifies the planned path with motion checks every `fraction` of the space's extent (the
  // space computes its segment length in setup()).
  const auto simplified_path = [&](double fraction) {
    og::PathGeometric path = planned;
    if (!manifold) {
      si->setStateValidityCheckingResolution(fraction);
      si->getStateSpace()->setup();
    }
    if (request.simplify == "full") {
      simplifier.simplify(path, simplify_stop);
    } else if (request.simplify == "shortcut") {
      simplifier.reduceVertices(path);
      simplifier.shortcutPath(path);
      simplifier.reduceVertices(path);
    }
    if (manifold) path.interpolate();  // keep the timed path on the constraint manifold
    std::vector<std::vector<double>> points;
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      const double* x = values(path.getState(i));
      points.emplace_back(x, x + dim);
    }
    return points;
  };
  // Shortcut candidates are first checked twice as coarsely as the planner's motions, which is
  // cheap and almost always right: the exact check catches the rare miss, and only then is the
  // path simplified again at the planner's resolution.
  std::vector<std::vector<double>> simplified = simplified_path(manifold ? resolution : 2 * resolution);
  if (!manifold && !clear_path(simplified)) simplified = simplified_path(resolution);
  result.simplify_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - simplify_start).count();

  // Round the corners so the arm need not stop at each waypoint (a constrained path is already
  // dense along its manifold); keep the unrounded path if the rounded one does not check out.
  result.path = manifold ? simplified : round_corners(simplified, kBlendRadius, clear_motion);
  result.valid = clear_path(result.path);
  if (!result.valid && !manifold) {
    result.path = simplified;
    result.valid = clear_path(result.path);
  }
  result.path_length = path_length(result.path);

  TimingLimits limits;
  for (int v : vars) {
    limits.velocity.push_back(robot.variables()[v].limits.velocity * request.velocity_scale);
    limits.acceleration.push_back(robot.variables()[v].limits.acceleration *
                                  request.acceleration_scale);
  }
  result.trajectory = time_parameterize(result.path, limits);

  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  const auto timed = result.trajectory.positions;
  for (std::size_t i = 0; i < timed.size(); ++i) {
    const JointVector q = full_vector(problem->start, vars, timed[i].data());
    const Eigen::Vector3d ee = link_pose(robot, q, robot.end_effector()).translation();
    if (i > 0) result.ee_path_length += (ee - previous).norm();
    previous = ee;
    if (request.path_constraint) {
      const auto deviation =
          orientation_deviation(robot, scene.base_pose, q, *request.path_constraint);
      result.max_orientation_deviation =
          std::max(result.max_orientation_deviation, deviation.cwiseAbs().maxCoeff());
    }
  }
  result.validity_checks = checker->checks() + exact.checks();
  result.success = result.valid;
  if (!result.valid) result.error = "the path collides between the planner's checks";
  return result;
}

}  // namespace

ArmPlanResult solve_arm_plan(const ArmPlanProblemPtr& problem,
                             const std::function<bool()>& cancelled) {
  const auto& request = problem->request;
  const auto start = std::chrono::steady_clock::now();
  auto result = solve_once(problem, 1.0, request.timeout, cancelled);
  // A path that collides between the planner's checks: plan again with checks twice as fine.
  const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!result.success && !result.trajectory.empty() && !result.valid &&
      spent < request.timeout && !(cancelled && cancelled())) {
    auto retry = solve_once(problem, 2.0, request.timeout - spent, cancelled);
    retry.planning_time += result.planning_time;
    retry.simplify_time += result.simplify_time;
    retry.validity_checks += result.validity_checks;
    result = std::move(retry);
  }
  return result;
}

ArmPlanResult plan_arm(const PlanningScenePtr& scene, const ArmPlanRequest& request,
                       const std::function<bool()>& cancelled) {
  return solve_arm_plan(prepare_arm_plan(scene, request), cancelled);
}

}  // namespace porthos::planning
