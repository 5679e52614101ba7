#pragma once
// Inverse kinematics of a link pose by damped least squares over a group's joints, clamped to
// their limits, with random restarts; optionally keeping only collision-free solutions.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "porthos/planning/kinematics.hpp"
#include "porthos/planning/robot_model.hpp"

namespace porthos::planning {

struct IkRequest {
  int link = -1;                        // -1: the model's end effector
  Isometry target;                      // in the robot's root frame
  double position_tolerance = 1e-3;     // m
  double orientation_tolerance = 0.01;  // rad
  bool orientation = true;              // false: position only
  int max_attempts = 200;               // restarts (the first from the seed): the budget
  double hard_timeout = 2.0;            // s, a guard only: answers never depend on load below it
  int max_solutions = 1;                // distinct solutions wanted
  std::uint64_t seed = 1;
  // Accepts or rejects a full joint vector (e.g. collision-free); empty: accept all.
  std::function<bool(const JointVector&)> accept;
  // Second choice, asked only of what `accept` refused (e.g. a laxer check): its solutions are
  // returned when `accept` takes none, as a second solve with it as `accept` would return them
  // (both share one hard_timeout).
  std::function<bool(const JointVector&)> accept_otherwise;
};

struct IkResult {
  std::vector<JointVector> solutions;  // full vectors, nearest to the seed first
  // The best attempt's errors when nothing was found (or of the first solution).
  double position_error = 0.0;
  double orientation_error = 0.0;
  int attempts = 0;
  int rejected = 0;        // converged but refused by `accept`
  bool otherwise = false;  // the solutions are `accept_otherwise`'s
  // m by which the target lies beyond everything the group's chain can reach (its links' lengths
  // summed from the first moving joint): no attempt is made then. 0 when within reach.
  double beyond_reach = 0.0;
};

// `seed` is a full joint vector; only `group`'s variables change.
IkResult solve_ik(const RobotModel& model, const std::vector<int>& group, const JointVector& seed,
                  const IkRequest& request);

// Why a result with no solution has none, for an error message: how far beyond reach the target
// is, or how close the best attempt came.
std::string unreachable_reason(const IkResult& result);

}  // namespace porthos::planning
