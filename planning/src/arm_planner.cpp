#include "porthos/planning/arm_planner.hpp"

#include "arm_problem.hpp"
#include "stepped_motion_validator.hpp"
#include "validity_memo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>
#include <thread>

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
#include "porthos/planning/swept_path.hpp"

namespace porthos::planning {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace detail {

// The first four distinct pairs in contact.
std::string describe(const std::vector<Contact>& contacts) {
  std::vector<std::string> pairs;
  for (const auto& c : contacts) {
    const std::string pair = c.first + " / " + c.second;
    if (std::find(pairs.begin(), pairs.end(), pair) == pairs.end()) pairs.push_back(pair);
    if (pairs.size() == 4) break;
  }
  std::ostringstream out;
  for (std::size_t i = 0; i < pairs.size(); ++i) out << (i ? ", " : "") << pairs[i];
  return out.str();
}

CollisionOptions collision_options(const ArmPlanRequest& request, const std::vector<int>& vars) {
  CollisionOptions options = request.collision;
  options.moving_variables = vars;
  return options;
}

JointVector full_vector(const JointVector& base, const std::vector<int>& vars, const double* x) {
  JointVector q = base;
  for (std::size_t k = 0; k < vars.size(); ++k) q[vars[k]] = x[k];
  return q;
}

}  // namespace detail

using detail::collision_options;
using detail::describe;
using detail::full_vector;

namespace {

constexpr double kLimitSlack = 0.02;     // rad: measured joints may sit a little past a limit
constexpr double kFarBeyondReach = 5.0;  // m from the base: no arm's goal, a unit mistake

// "goal: joint 'elbow_pitch' at 5 rad is outside its limits [-1.9, 1.9] rad"
std::string outside_limits(const std::string& which, const std::string& joint, double value,
                           double lower, double upper) {
  std::ostringstream out;
  out.precision(4);
  out << which << ": joint '" << joint << "' at " << value << " rad is outside its limits ["
      << lower << ", " << upper << "] rad";
  return out.str();
}
constexpr double kBlendRadius = 0.15;  // rad, joint-space distance of a corner blend
// rad, joint-space distance: RRTConnect's longest extension in the arm's joint space unless the
// request sets "range". OMPL's default, a fifth of the space's extent (1.52 rad), grows trees
// whose paths the simplifier cannot straighten in one pass: 0.5 gave a 0.54 m gripper path
// against 0.65 m at the same cost (table 4.2, docs/BENCHMARKS.md). Not on the constraint
// manifold, where it made planning slower.
constexpr double kJointSpaceRange = 0.5;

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
        problem_(problem),
        constraint_(c) {}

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

}  // namespace

namespace {

// Planner, limits and options: what needs no geometry.
void check_request(const RobotModel& robot, const ArmPlanRequest& request) {
  if (!robot.groups().count(request.group)) {
    throw PlanRequestError(ErrorCode::unknown_group, "unknown group '" + request.group + "'");
  }
  if (!(request.timeout > 0.0 && request.timeout <= kMaxPlanningTimeout)) {
    throw PlanRequestError(
        ErrorCode::out_of_range,
        "timeout must be in (0, " + std::to_string(static_cast<int>(kMaxPlanningTimeout)) + "] s");
  }
  if (!(request.velocity_scale > 0.0 && request.velocity_scale <= 1.0) ||
      !(request.acceleration_scale > 0.0 && request.acceleration_scale <= 1.0)) {
    throw PlanRequestError(ErrorCode::out_of_range,
                           "velocity and acceleration scales must be in (0, 1]");
  }
  check_geometric_planner(request.planner, request.params);
  // OMPL 1.5's BiTRRT can loop forever in connectTrees on a constrained (projected) space: its
  // extension keeps "advancing" without getting closer and never polls the termination
  // condition, so neither the timeout nor a cancel would free the worker (seen in table_can).
  if (request.path_constraint && request.planner == "BiTRRT") {
    throw PlanRequestError(ErrorCode::unsupported_planner,
                           "BiTRRT cannot be stopped reliably on a path-constrained problem; use "
                           "RRTConnect, RRT, PRM, KPIECE1 or EST");
  }
}

bool within_constraint(const PlanningScene& scene, const JointVector& q,
                       const std::optional<OrientationConstraint>& constraint) {
  return !constraint ||
         satisfies(orientation_deviation(*scene.robot, scene.base_pose, q, *constraint),
                   *constraint);
}

// The unpadded distance from q to what the plan is checked against, and the closest pair: what
// a refused start or a failed plan reports.
CollisionOptions unpadded_options(const ArmPlanProblem& problem) {
  auto options = collision_options(problem.request, problem.variables);
  options.padding = 0.0;
  return options;
}

Clearance bare_clearance(const ArmPlanProblem& problem, const JointVector& q) {
  CollisionChecker checker(problem.scene, unpadded_options(problem));
  return checker.world_clearance(q);
}

std::string clearance_text(const Clearance& c) {
  std::ostringstream out;
  out.precision(3);
  if (!std::isfinite(c.distance)) return "nothing to collide with";
  out << c.distance * 1000.0 << " mm";
  if (!c.first.empty()) out << " (" << c.first << " / " << c.second << ")";
  return out.str();
}

// A start that collides only with the padding: planning could not leave it, so it is refused at
// once with what to change.
[[noreturn]] void refuse_start_in_padding(const ArmPlanProblem& problem, CollisionChecker& checker,
                                          const JointVector& start) {
  CollisionChecker bare(problem.scene, unpadded_options(problem));
  if (!bare.valid(start)) {
    throw PlanRequestError(ErrorCode::start_in_collision,
                           "the start state is in collision: " + describe(checker.contacts(start)));
  }
  const double padding = problem.request.collision.padding;
  std::ostringstream why;
  why << "the start state is within the collision padding (" << padding * 1000.0 << " mm) of "
      << describe(checker.contacts(start))
      << ", though not in collision: its clearance to the world is "
      << clearance_text(bare.world_clearance(start))
      << "; move the arm clear first, or plan with a smaller \"collision\": {\"padding\": ...}";
  throw PlanRequestError(ErrorCode::start_within_padding, why.str());
}

// The current state, nudged into the limits when it sits just past one; collision-free and
// within the path constraint.
JointVector prepare_start(const ArmPlanProblem& problem, CollisionChecker& checker) {
  const auto& scene = *problem.scene;
  const auto& robot = *scene.robot;
  JointVector start = scene.current;
  for (int v : problem.variables) {
    const auto& variable = robot.variables()[v];
    double& value = start[v];
    if (value < variable.limits.lower - kLimitSlack ||
        value > variable.limits.upper + kLimitSlack) {
      throw PlanRequestError(ErrorCode::start_out_of_limits,
                             outside_limits("start", variable.name, value, variable.limits.lower,
                                            variable.limits.upper));
    }
    value = std::clamp(value, variable.limits.lower, variable.limits.upper);
  }
  const auto* line = std::get_if<CartesianGoal>(&problem.request.goal);
  const bool checked = line == nullptr || line->avoid_collisions;  // a line may start in contact
  if (checked && !checker.valid(start)) refuse_start_in_padding(problem, checker, start);
  if (!within_constraint(scene, start, problem.request.path_constraint)) {
    throw PlanRequestError(ErrorCode::start_violates_constraint,
                           "the start state's gripper orientation is outside the path constraint");
  }
  return start;
}

JointVector joint_goal(const ArmPlanProblem& problem, const JointGoal& goal,
                       CollisionChecker& checker) {
  const auto& robot = *problem.scene->robot;
  const auto& vars = problem.variables;
  if (goal.positions.size() != vars.size()) {
    throw PlanRequestError(ErrorCode::invalid_goal,
                           "the joint goal needs one value per group joint");
  }
  JointVector q = problem.start;
  for (std::size_t k = 0; k < vars.size(); ++k) {
    const auto& variable = robot.variables()[vars[k]];
    const double value = goal.positions[k];
    if (!std::isfinite(value) || value < variable.limits.lower || value > variable.limits.upper) {
      throw PlanRequestError(ErrorCode::out_of_range,
                             outside_limits("goal", variable.name, value, variable.limits.lower,
                                            variable.limits.upper));
    }
    q[vars[k]] = value;
  }
  if (!checker.valid(q)) {
    throw PlanRequestError(ErrorCode::goal_in_collision,
                           "the goal state is in collision: " + describe(checker.contacts(q)));
  }
  if (!within_constraint(*problem.scene, q, problem.request.path_constraint)) {
    throw PlanRequestError(ErrorCode::goal_violates_constraint,
                           "the goal's gripper orientation is outside the path constraint");
  }
  return q;
}

// A goal metres beyond anything the arm could reach is refused before IK spends its attempts on
// it, saying how far it is: usually millimetres sent as metres.
void check_within_reach(const PoseGoal& pose) {
  const double distance = pose.target.translation().norm();  // the target is in the root frame
  if (distance <= kFarBeyondReach) return;
  std::ostringstream message;
  message.precision(4);
  message << "the goal is " << distance << " m from the robot's base, far beyond the arm's "
          << "reach: positions are in metres (were millimetres sent?)";
  throw PlanRequestError(ErrorCode::goal_unreachable, message.str());
}

// Collision-free IK solutions of a pose goal, within the path constraint. Solutions that keep
// half a swept spacing beyond the padding come first (the final swept check can leave them in
// any direction); only when there are none, those that keep just the padding (found in the same
// solve: what the roomy check refused, checked again).
std::vector<JointVector> pose_goals(const ArmPlanProblem& problem, const PoseGoal& pose,
                                    CollisionChecker& checker) {
  const auto& scene = *problem.scene;
  const auto& request = problem.request;
  CollisionOptions roomy = collision_options(request, problem.variables);
  roomy.padding += request.swept_spacing / 2;
  CollisionChecker roomy_checker(problem.scene, roomy);
  IkRequest ik;
  ik.target = pose.target;
  ik.position_tolerance = pose.position_tolerance;
  ik.orientation_tolerance = pose.orientation_tolerance;
  ik.orientation = pose.orientation;
  ik.max_solutions = std::max(1, request.goal_samples);
  ik.seed = request.seed.value_or(1);
  ik.hard_timeout = std::max(ik.hard_timeout, request.timeout);  // the plan's budget bounds it
  const auto within = [&](const JointVector& q) {
    return within_constraint(scene, q, request.path_constraint);
  };
  ik.accept = [&](const JointVector& q) { return within(q) && roomy_checker.valid(q); };
  ik.accept_otherwise = [&](const JointVector& q) { return within(q) && checker.valid(q); };
  auto solved = solve_ik(*scene.robot, problem.variables, problem.start, ik);
  if (!solved.solutions.empty()) return std::move(solved.solutions);
  if (solved.rejected > 0) {
    throw PlanRequestError(
        ErrorCode::goal_in_collision,
        "the goal pose is reachable only in collision" +
            std::string(request.path_constraint ? " or outside the path constraint" : ""));
  }
  throw PlanRequestError(ErrorCode::goal_unreachable,
                         "the goal pose is unreachable (" + unreachable_reason(solved) + ")");
}

}  // namespace

ArmPlanProblemPtr prepare_arm_plan(const PlanningScenePtr& scene, const ArmPlanRequest& asked) {
  ArmPlanRequest request = asked;
  request.planner = canonical_planner_name(request.planner, geometric_planner_names());
  check_request(*scene->robot, request);
  auto problem = std::make_shared<ArmPlanProblem>();
  problem->scene = scene;
  problem->request = request;
  problem->variables = scene->robot->group(request.group);
  CollisionChecker checker(scene, collision_options(request, problem->variables));
  problem->start = prepare_start(*problem, checker);
  if (const auto* joints = std::get_if<JointGoal>(&request.goal)) {
    problem->goals.push_back(joint_goal(*problem, *joints, checker));
  } else if (const auto* line = std::get_if<CartesianGoal>(&request.goal)) {
    detail::check_cartesian(*problem, *line);
  } else {
    check_within_reach(std::get<PoseGoal>(request.goal));
    problem->goals = pose_goals(*problem, std::get<PoseGoal>(request.goal), checker);
  }
  return problem;
}

namespace {

// The OMPL space of one attempt: the group's joint space, projected onto the orientation
// constraint's manifold when the request has one.
struct ArmSpace {
  unsigned dim = 0;
  std::shared_ptr<ob::ProjectedStateSpace> manifold;
  ob::SpaceInformationPtr si;

  // The joint values of a state of either space.
  const double* values(const ob::State* state) const {
    if (manifold) return state->as<ob::ConstrainedStateSpace::StateType>()->data();
    return state->as<ob::RealVectorStateSpace::StateType>()->values;
  }
  void set_values(ob::State* state, const JointVector& q, const std::vector<int>& vars) const {
    for (unsigned k = 0; k < dim; ++k) {
      if (manifold) {
        (*state->as<ob::ConstrainedStateSpace::StateType>())[k] = q[vars[k]];
      } else {
        state->as<ob::RealVectorStateSpace::StateType>()->values[k] = q[vars[k]];
      }
    }
  }
  std::vector<std::vector<double>> points(const og::PathGeometric& path) const {
    std::vector<std::vector<double>> out;
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      const double* x = values(path.getState(i));
      out.emplace_back(x, x + dim);
    }
    return out;
  }
};

ArmSpace make_space(const ArmPlanProblem& problem, double refinement) {
  const auto& robot = *problem.scene->robot;
  const auto& vars = problem.variables;
  ArmSpace space;
  space.dim = static_cast<unsigned>(vars.size());
  auto joint_space = std::make_shared<ob::RealVectorStateSpace>(space.dim);
  ob::RealVectorBounds bounds(space.dim);
  for (unsigned k = 0; k < space.dim; ++k) {
    bounds.setLow(k, robot.variables()[vars[k]].limits.lower);
    bounds.setHigh(k, robot.variables()[vars[k]].limits.upper);
  }
  joint_space->setBounds(bounds);
  if (const auto& constraint = problem.request.path_constraint) {
    auto manifold_constraint = std::make_shared<OrientationManifold>(problem, *constraint);
    space.manifold = std::make_shared<ob::ProjectedStateSpace>(joint_space, manifold_constraint);
    space.manifold->setDelta(ompl::magic::CONSTRAINED_STATE_SPACE_DELTA / refinement);
    space.si = std::make_shared<ob::ConstrainedSpaceInformation>(space.manifold);
  } else {
    space.si = std::make_shared<ob::SpaceInformation>(joint_space);
  }
  return space;
}

// One collision checker per thread that asks: OMPL's PRM and PRMstar grow their roadmap in a
// second thread, and a checker poses its FCL objects in place.
class PerThreadCheckers {
 public:
  PerThreadCheckers(const ArmPlanProblem& problem, CollisionOptions options)
      : problem_(problem), options_(std::move(options)) {}

  bool valid(const double* x) {
    Entry& entry = mine();
    if (const auto known = entry.memo.find(x)) return *known;
    const auto& vars = problem_.variables;
    for (std::size_t k = 0; k < vars.size(); ++k) entry.scratch[vars[k]] = x[k];
    const bool answer = entry.checker->valid(entry.scratch);
    entry.memo.store(x, answer);
    return answer;
  }

  std::size_t checks() const {
    std::lock_guard lock(mutex_);
    std::size_t total = 0;
    for (const auto& entry : entries_) total += entry->checker->checks();
    return total;
  }

 private:
  struct Entry {
    std::thread::id thread;
    std::unique_ptr<CollisionChecker> checker;
    JointVector scratch;
    ValidityMemo memo;  // this thread's answers so far
  };

  Entry& mine() {
    const auto id = std::this_thread::get_id();
    std::lock_guard lock(mutex_);
    for (auto& entry : entries_) {
      if (entry->thread == id) return *entry;
    }
    entries_.push_back(std::make_unique<Entry>(
        Entry{id, std::make_unique<CollisionChecker>(problem_.scene, options_), problem_.start,
              ValidityMemo(problem_.variables.size())}));
    return *entries_.back();
  }

  const ArmPlanProblem& problem_;
  const CollisionOptions options_;
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<Entry>> entries_;
};

// The start and goals in group order: they keep the padding already (checked when prepared).
std::vector<std::vector<double>> endpoints(const ArmPlanProblem& problem) {
  std::vector<std::vector<double>> out;
  const auto group_values = [&](const JointVector& q) {
    std::vector<double> values;
    for (int v : problem.variables) values.push_back(q[v]);
    return values;
  };
  out.push_back(group_values(problem.start));
  for (const auto& goal : problem.goals) out.push_back(group_values(goal));
  return out;
}

// The planner keeps half a swept spacing more than asked, so that the final swept check
// (padding + spacing / 2 at every step) finds room along its paths.
CollisionOptions planner_options(const ArmPlanProblem& problem) {
  CollisionOptions options = collision_options(problem.request, problem.variables);
  options.padding += problem.request.swept_spacing / 2;
  return options;
}

void set_up(og::SimpleSetup& setup, const ArmSpace& space, const ArmPlanProblem& problem,
            const std::shared_ptr<ob::GoalStates>& goals) {
  ob::ScopedState<> start(space.si->getStateSpace());
  space.set_values(start.get(), problem.start, problem.variables);
  setup.setStartState(start);
  for (const auto& goal : problem.goals) {
    ob::ScopedState<> state(space.si->getStateSpace());
    space.set_values(state.get(), goal, problem.variables);
    goals->addState(state);
  }
  setup.setGoal(goals);
  PlannerParams params = problem.request.params;
  if (!space.manifold && problem.request.planner == "RRTConnect" && !params.contains("range")) {
    params["range"] = std::to_string(kJointSpaceRange);
  }
  setup.setPlanner(make_geometric_planner(problem.request.planner, space.si, params));
}

// A failed plan says how much room its start and goal had: a start or goal that keeps little
// more than the padding is the usual reason a planner finds no way out.
void explain_failure(const ArmPlanProblem& problem, ArmPlanResult& result) {
  result.start_clearance = bare_clearance(problem, problem.start);
  if (!problem.goals.empty())
    result.goal_clearance = bare_clearance(problem, problem.goals.front());
  result.error += "; start clearance " + clearance_text(*result.start_clearance);
  if (result.goal_clearance) result.error += ", goal " + clearance_text(*result.goal_clearance);
}

std::string failure_reason(ob::PlannerStatus status, bool cancelled) {
  if (cancelled) return "canceled";
  if (status == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
    return "only an approximate solution was found within the timeout";
  }
  return "no solution found within the timeout (" + status.asString() + ")";
}

// One round of OMPL's simplification steps, as simplify() runs it first whatever its time
// limit (the limit bounds its repeats, and here the search for a better goal): repeating them
// until nothing changes cost three times as much in the joint space for a path 4% shorter
// (table 4.2, docs/BENCHMARKS.md). simplify()'s checkAndRepair is left out: every state the
// steps move is checked, and the swept check follows.
void simplify_once(og::PathSimplifier& simplifier, og::PathGeometric& path,
                   const ob::PlannerTerminationCondition& stop) {
  simplifier.reduceVertices(path);
  simplifier.collapseCloseVertices(path);
  simplifier.shortcutPath(path);
  simplifier.findBetterGoal(path, stop);
  simplifier.shortcutPath(path);
  simplifier.reduceVertices(path);
  simplifier.smoothBSpline(path, 3, path.length() / 100.0);
}

// Simplifies the planned path. Shortcut candidates are first checked twice as coarsely as the
// planner's motions, which is cheap; the exact check refuses more than half of those paths (15
// of 25 in a counting run), and then the path is simplified again at the planner's resolution.
// Simplifying at that resolution at once was quicker but its paths were refused (and replanned)
// twice as often, so the call was slower (docs/BENCHMARKS.md, issue 18).
std::vector<std::vector<double>> simplify(const og::PathGeometric& planned, const ArmSpace& space,
                                          const ArmPlanProblem& problem,
                                          const std::shared_ptr<ob::GoalStates>& goals,
                                          double resolution, SweptPathChecker& exact) {
  const auto& request = problem.request;
  og::PathSimplifier simplifier(space.si, goals);
  const auto stop = ob::timedPlannerTerminationCondition(request.simplify_timeout);
  // The planner's validator goes back in place however this returns.
  struct RestoreValidator {
    const ob::SpaceInformationPtr& si;
    const ob::MotionValidatorPtr validator;
    ~RestoreValidator() { si->setMotionValidator(validator); }
  };
  const RestoreValidator restore{space.si, space.si->getMotionValidator()};
  // Simplifies with `validator` checking the shortcuts' motions.
  const auto simplified_with = [&](const ob::MotionValidatorPtr& validator) {
    og::PathGeometric path = planned;
    space.si->setMotionValidator(validator);
    switch (request.simplify) {
      case SimplifyMode::full:
        if (space.manifold) {
          simplifier.simplify(path, stop);
        } else {
          simplify_once(simplifier, path, stop);
        }
        break;
      case SimplifyMode::shortcut:
        simplifier.reduceVertices(path);
        simplifier.shortcutPath(path);
        simplifier.reduceVertices(path);
        break;
      case SimplifyMode::none:
        break;
    }
    if (space.manifold) path.interpolate();  // keep the timed path on the constraint manifold
    return space.points(path);
  };
  // The planner's own validator checks at `resolution`.
  if (space.manifold) return simplified_with(restore.validator);
  auto simplified = simplified_with(std::make_shared<SteppedMotionValidator>(
      space.si, 2 * resolution * space.si->getMaximumExtent()));
  if (!exact.clear_path(simplified)) simplified = simplified_with(restore.validator);
  return simplified;
}

}  // namespace

bool detail::time_and_measure(ArmPlanResult& result, const ArmPlanProblem& problem) {
  const auto& robot = *problem.scene->robot;
  const auto& request = problem.request;
  TimingLimits limits;
  for (int v : problem.variables) {
    limits.velocity.push_back(robot.variables()[v].limits.velocity * request.velocity_scale);
    limits.acceleration.push_back(robot.variables()[v].limits.acceleration *
                                  request.acceleration_scale);
  }
  result.trajectory = time_parameterize(result.path, limits);
  bool within = true;
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  const auto& timed = result.trajectory.positions;
  for (std::size_t i = 0; i < timed.size(); ++i) {
    const JointVector q = full_vector(problem.start, problem.variables, timed[i].data());
    const Eigen::Vector3d ee = link_pose(robot, q, robot.end_effector()).translation();
    if (i > 0) result.ee_path_length += (ee - previous).norm();
    previous = ee;
    result.ee_path.push_back(problem.scene->base_pose * ee);
    if (request.path_constraint) {
      const auto deviation =
          orientation_deviation(robot, problem.scene->base_pose, q, *request.path_constraint);
      result.max_orientation_deviation =
          std::max(result.max_orientation_deviation, deviation.cwiseAbs().maxCoeff());
      within = within && satisfies(deviation, *request.path_constraint);
    }
  }
  return within;
}

namespace {

// The planner's state validity checks: padded by half a swept spacing more than asked, except
// around the start and goals, which may keep little more than the padding: there the planner asks
// for half their margin beyond it (enough for the final check to advance along).
struct PlannerCheckers {
  std::shared_ptr<PerThreadCheckers> far;
  std::shared_ptr<PerThreadCheckers> near;
  std::size_t checks() const { return far->checks() + near->checks(); }
};

PlannerCheckers install_validity_checker(const ArmSpace& space, const ArmPlanProblem& problem,
                                         const SweptPathChecker& exact) {
  const auto& vars = problem.variables;
  const double spacing = exact.spacing();
  CollisionOptions near_end_options = collision_options(problem.request, vars);
  const auto& margins = exact.endpoint_margins();
  near_end_options.padding +=
      std::min(spacing / 2, *std::min_element(margins.begin(), margins.end()) / 2);
  PlannerCheckers checkers{std::make_shared<PerThreadCheckers>(problem, planner_options(problem)),
                           std::make_shared<PerThreadCheckers>(problem, near_end_options)};
  const auto ends = std::make_shared<const std::vector<std::vector<double>>>(endpoints(problem));
  const auto bound =
      std::make_shared<const TravelBound>(*problem.scene->robot, vars, problem.scene->attached);
  const double near_end = SweptPathChecker::kNearEndSpacings * spacing;
  space.si->setStateValidityChecker(
      [&space, checkers, ends, bound, near_end](const ob::State* state) {
        if (!space.si->satisfiesBounds(state)) return false;
        const double* x = space.values(state);
        for (const auto& end : *ends) {
          if (bound->travel(end, x) < near_end) return checkers.near->valid(x);
        }
        return checkers.far->valid(x);
      });
  return checkers;
}

// The planner's solution made final: simplified, corners rounded, checked at every point, timed
// and measured.
void finish_path(ArmPlanResult& result, const og::PathGeometric& solution, const ArmSpace& space,
                 const ArmPlanProblem& problem, const std::shared_ptr<ob::GoalStates>& goals,
                 double resolution, SweptPathChecker& exact) {
  const auto simplify_start = std::chrono::steady_clock::now();
  const auto simplified = simplify(solution, space, problem, goals, resolution, exact);
  result.simplify_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - simplify_start).count();

  // Round the corners so the arm need not stop at each waypoint (a constrained path is already
  // dense along its manifold); keep the unrounded path if the rounded one does not check out.
  const auto clear_motion = [&](const std::vector<double>& a, const std::vector<double>& b) {
    return exact.clear_motion(a, b);
  };
  result.path = space.manifold ? simplified : round_corners(simplified, kBlendRadius, clear_motion);
  result.valid = exact.clear_path(result.path);
  if (!result.valid && !space.manifold) {
    result.path = simplified;
    result.valid = exact.clear_path(result.path);
  }
  result.path_length = path_length(result.path);
  const bool constrained = detail::time_and_measure(result, problem);
  result.min_clearance = exact.min_clearance(result.path);
  if (!result.valid) {
    result.error = "the path comes closer than the padding between the planner's checks";
  } else if (!constrained) {
    result.valid = false;
    result.error = "the timed path leaves the orientation constraint's tolerance";
  }
  result.success = result.valid;
}

// One planning attempt with motion checks `refinement` times finer than the request's
// resolution (and, on the constraint manifold, than OMPL's default step along it).
ArmPlanResult solve_once(const ArmPlanProblemPtr& problem, double refinement, double timeout,
                         const std::function<bool()>& cancelled) {
  const auto& robot = *problem->scene->robot;
  const auto& request = problem->request;
  const auto& vars = problem->variables;
  const double resolution = request.resolution / refinement;

  ArmPlanResult result;
  result.planner = request.planner;
  result.variables = vars;
  result.collision = collision_options(request, vars);
  for (int v : vars) result.joint_names.push_back(robot.variables()[v].name);

  OmplRun run(request.seed, cancelled);
  if (!run.acquired()) {
    result.error = "canceled";
    return result;
  }
  const ArmSpace space = make_space(*problem, refinement);
  SweptPathChecker exact(problem->scene, collision_options(request, vars), vars, problem->start,
                         endpoints(*problem), request.swept_spacing / refinement);
  const auto checkers = install_validity_checker(space, *problem, exact);
  space.si->setStateValidityCheckingResolution(resolution);
  og::SimpleSetup setup(space.si);
  auto goals = std::make_shared<ob::GoalStates>(space.si);
  set_up(setup, space, *problem, goals);

  const auto stop = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(timeout),
      ob::PlannerTerminationCondition([&] { return cancelled && cancelled(); }));
  const ob::PlannerStatus status = setup.solve(stop);
  result.planning_time = setup.getLastPlanComputationTime();
  ob::PlannerData data(space.si);
  setup.getPlannerData(data);
  result.states_sampled = data.numVertices();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    result.validity_checks = checkers.checks();
    result.error = failure_reason(status, cancelled && cancelled());
    if (!(cancelled && cancelled())) explain_failure(*problem, result);
    return result;
  }
  finish_path(result, setup.getSolutionPath(), space, *problem, goals, resolution, exact);
  result.validity_checks = checkers.checks() + exact.checks();
  return result;
}

}  // namespace

ArmPlanResult solve_arm_plan(const ArmPlanProblemPtr& problem,
                             const std::function<bool()>& cancelled) {
  const auto& request = problem->request;
  if (std::holds_alternative<CartesianGoal>(request.goal)) {
    return detail::solve_cartesian(*problem, cancelled);
  }
  const auto start = std::chrono::steady_clock::now();
  auto result = solve_once(problem, 1.0, request.timeout, cancelled);
  // A path that collides between the planner's checks: plan again with checks twice as fine,
  // then four times, within the request's time.
  for (const double refinement : {2.0, 4.0}) {
    const double spent =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (result.success || result.trajectory.empty() || result.valid || spent >= request.timeout ||
        (cancelled && cancelled())) {
      break;
    }
    auto retry = solve_once(problem, refinement, request.timeout - spent, cancelled);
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
