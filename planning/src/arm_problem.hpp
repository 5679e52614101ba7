#pragma once
// Inside the arm planner: the validated problem that prepare_arm_plan() hands to the solvers
// (the sampling planners in arm_planner.cpp, the Cartesian path in cartesian_path.cpp) and the
// steps they share.

#include <functional>
#include <string>
#include <vector>

#include "porthos/planning/arm_planner.hpp"

namespace porthos::planning {

struct ArmPlanProblem {
  PlanningScenePtr scene;
  ArmPlanRequest request;
  std::vector<int> variables;
  JointVector start;               // full vector
  std::vector<JointVector> goals;  // full vectors (none for a Cartesian path)
};

namespace detail {

// The request's collision options, moving the group's variables.
CollisionOptions collision_options(const ArmPlanRequest& request, const std::vector<int>& vars);
// "link / object, ..." for an error message.
std::string describe(const std::vector<Contact>& contacts);
// `base` with the group's variables set from `x`.
JointVector full_vector(const JointVector& base, const std::vector<int>& vars, const double* x);
// Times result.path and measures the gripper's travel (and orientation deviation); false when a
// timed point leaves the orientation constraint's tolerance.
bool time_and_measure(ArmPlanResult& result, const ArmPlanProblem& problem);

// A Cartesian path's result (cartesian_path.cpp).
ArmPlanResult solve_cartesian(const ArmPlanProblem& problem,
                              const std::function<bool()>& cancelled);
// Its request checks, run by prepare_arm_plan(); throws PlanRequestError.
void check_cartesian(const ArmPlanProblem& problem, const CartesianGoal& goal);

}  // namespace detail

}  // namespace porthos::planning
