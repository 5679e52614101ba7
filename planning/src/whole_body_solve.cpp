// Solving a prepared whole-body problem: the goal chosen (for a pose goal the arm cannot reach
// from where the base stands, by base placement), OMPL plans in WholeBodySpace, the path is
// simplified, checked every kWholeBodyCheckStep of travel, and timed.

#include <chrono>
#include <mutex>

#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>

#include "porthos/planning/base_placement.hpp"
#include "porthos/planning/ompl_support.hpp"
#include "whole_body_problem.hpp"

namespace porthos::planning {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A pose goal the arm cannot reach from where the base stands: the nearest base placement from
// which it can (IK over the arm at each candidate), or nullopt.
std::optional<WholeBodyConfiguration> place_for_goal(const WholeBodyPlanProblem& problem,
                                                     const std::function<bool()>& stop) {
  const auto& goal = std::get<WholeBodyPoseGoal>(problem.request.goal);
  std::optional<WholeBodyConfiguration> found;
  WholeBodyChecker checker(problem);
  const auto works = [&](const PlanningScenePtr& moved) {
    if (stop()) return false;  // the rest of the candidates go by at once
    found = pose_goal_at(problem, checker, base_pose_2d(*moved), 40);
    return found.has_value();
  };
  BasePlacementOptions options;
  options.stop_error = 0.0;  // the whole-body executor tracks the base as it drives
  if (!place_base(problem.scene, goal.target.translation().head<2>(), works, options)) {
    return std::nullopt;
  }
  return found;
}

std::vector<WholeBodyConfiguration> as_configurations(og::PathGeometric& path, std::size_t arm) {
  std::vector<WholeBodyConfiguration> out;
  for (const auto* state : path.getStates())
    out.push_back(WholeBodySpace::configuration(state, arm));
  return out;
}

// Vertex reduction and shortcuts only: OMPL's B-spline smoothing would add many short segments,
// and the base stops between the turn and the drive of each.
std::vector<WholeBodyConfiguration> simplified(og::PathGeometric path,
                                               const ob::SpaceInformationPtr& si) {
  og::PathSimplifier simplifier(si);
  simplifier.reduceVertices(path);
  simplifier.shortcutPath(path);
  simplifier.reduceVertices(path);
  return as_configurations(path, si->getStateDimension() - 3);
}

// OMPL's run: the path found, or the reason none was.
std::optional<og::PathGeometric> run_planner(const WholeBodyPlanProblem& problem,
                                             const ob::SpaceInformationPtr& si, double timeout,
                                             const std::function<bool()>& cancelled,
                                             WholeBodyPlanResult& result) {
  og::SimpleSetup setup(si);
  ob::ScopedState<> start(si->getStateSpace());
  WholeBodySpace::set(start.get(), problem.start);
  ob::ScopedState<> goal(si->getStateSpace());
  WholeBodySpace::set(goal.get(), result.goal);
  setup.setStartAndGoalStates(start, goal);
  setup.setPlanner(make_geometric_planner(problem.request.planner, si, problem.request.params));
  const auto stop = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(timeout),
      ob::PlannerTerminationCondition([&] { return cancelled && cancelled(); }));
  const auto status = setup.solve(stop);
  result.planning_time = setup.getLastPlanComputationTime();
  if (status == ob::PlannerStatus::EXACT_SOLUTION) return setup.getSolutionPath();
  result.error = cancelled && cancelled() ? "canceled"
                 : status == ob::PlannerStatus::APPROXIMATE_SOLUTION
                     ? "no path found within the timeout (only an approximate solution)"
                     : "no path found within the timeout";
  return std::nullopt;
}

}  // namespace

bool clear_whole_body_path(const WholeBodyPlanProblem& problem, WholeBodyChecker& checker,
                           const std::vector<WholeBodyConfiguration>& path) {
  const TravelBound arm(*problem.scene->robot, problem.arm, problem.scene->attached);
  if (!checker.valid(path.front())) return false;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const int steps = check_steps(problem, arm, path[k - 1], path[k], kWholeBodyCheckStep);
    for (int s = 1; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      if (!checker.valid(between(path[k - 1], path[k], t, problem.request.turn_weight))) {
        return false;
      }
    }
  }
  return true;
}

bool whole_body_path_clear(const PlanningScenePtr& scene, const WholeBodyPlanResult& plan) {
  if (plan.path.empty()) return false;
  WholeBodyPlanProblem problem;
  problem.scene = scene;
  problem.request.collision = plan.collision;
  problem.request.turn_weight = plan.turn_weight;
  problem.arm = plan.arm_variables;
  problem.base_reach = plan.base_reach;
  WholeBodyChecker checker(problem, checked_padding(0.0), checked_padding(0.0));
  return clear_whole_body_path(problem, checker, plan.path);
}

WholeBodyPlanResult solve_whole_body_plan(const WholeBodyPlanProblemPtr& problem_in,
                                          const std::function<bool()>& cancelled) {
  const auto started = Clock::now();
  auto problem = std::make_shared<WholeBodyPlanProblem>(*problem_in);
  WholeBodyPlanResult result;
  result.planner = problem->request.planner;
  result.start = problem->start;
  result.arm_variables = problem->arm;
  result.collision = problem->request.collision;
  result.turn_weight = problem->request.turn_weight;
  result.base_reach = problem->base_reach;
  for (int v : problem->arm)
    result.arm_joint_names.push_back(problem->scene->robot->variables()[v].name);
  OmplRun run(problem->request.seed, cancelled);
  if (!run.acquired()) {
    result.error = "canceled";
    return result;
  }
  if (!problem->goal_known) {
    const auto stop = [&] {
      return (cancelled && cancelled()) || seconds_since(started) > problem->request.timeout;
    };
    const auto placed = place_for_goal(*problem, stop);
    if (!placed) {
      result.error =
          cancelled && cancelled() ? "canceled"
          : stop() ? "no base pose found within the timeout from which the arm reaches the pose"
                   : "the pose is out of reach from every base pose tried around it";
      return result;
    }
    problem->goal = *placed;
    problem->bounds = plane_bounds(*problem);  // around the goal chosen, not the start alone
  }
  result.goal = problem->goal;
  auto space = std::make_shared<WholeBodySpace>(*problem);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  auto checker = std::make_shared<WholeBodyChecker>(*problem);
  // The space, not the SpaceInformation that keeps this function (a cycle never freed); one
  // checker behind a lock, as PRM's goal thread checks alongside its roadmap's.
  const std::size_t arm = problem->arm.size();
  auto lock = std::make_shared<std::mutex>();
  si->setStateValidityChecker([space, checker, lock, arm](const ob::State* state) {
    if (!space->satisfiesBounds(state)) return false;
    std::lock_guard guard(*lock);
    return checker->valid(WholeBodySpace::configuration(state, arm));
  });
  si->setStateValidityCheckingResolution(0.002);
  si->setup();
  const double remaining = std::max(0.01, problem->request.timeout - seconds_since(started));
  auto found = run_planner(*problem, si, remaining, cancelled, result);
  if (!found) {
    result.validity_checks = checker->checks();
    return result;
  }
  const auto simplify_start = Clock::now();
  result.path = simplified(*found, si);
  result.simplify_time = seconds_since(simplify_start);
  result.valid = clear_whole_body_path(*problem, *checker, result.path);
  if (!result.valid) {
    result.path = as_configurations(*found, problem->arm.size());
    result.valid = clear_whole_body_path(*problem, *checker, result.path);
  }
  result.validity_checks = checker->checks();
  if (!result.valid) {
    result.error = "the path comes closer than the padding between the planner's checks";
    return result;
  }
  time_whole_body_path(*problem, result);
  result.success = true;
  return result;
}

WholeBodyPlanResult plan_whole_body(const PlanningScenePtr& scene,
                                    const WholeBodyPlanRequest& request,
                                    const std::function<bool()>& cancelled) {
  return solve_whole_body_plan(prepare_whole_body_plan(scene, request), cancelled);
}

}  // namespace porthos::planning
