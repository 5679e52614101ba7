#pragma once
// OMPL's geometric and control (kinodynamic) planners by name, with their parameters passed through
// as strings.

#include <map>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/control/SpaceInformation.h>

namespace porthos::planning {

// The longest a plan may take (s), arm or base.
constexpr double kMaxPlanningTimeout = 300.0;

using PlannerParams = std::map<std::string, std::string>;

// The geometric planners that apply to a joint space (single-threaded, no extra inputs).
const std::vector<std::string>& geometric_planner_names();

// `name` spelled as in `names` when it matches one of them ignoring case ("rrtconnect" ->
// "RRTConnect"), else `name` as it is.
std::string canonical_planner_name(const std::string& name, const std::vector<std::string>& names);

// Throws std::invalid_argument for an unknown name, an unknown parameter or a refused value.
ompl::base::PlannerPtr make_geometric_planner(const std::string& name,
                                              const ompl::base::SpaceInformationPtr& si,
                                              const PlannerParams& params = {});

// Checks a planner name and its parameters without creating a planner for the run: names and
// values are tried on one prototype per planner, so validation draws no seeds from OMPL's
// global seed generator (seeded runs stay reproducible). Throws PlanRequestError
// unknown_planner or invalid_parameter.
void check_geometric_planner(const std::string& name, const PlannerParams& params);

// The control planners for the differential drive: RRT, EST, KPIECE1, SST, PDST.
const std::vector<std::string>& kinodynamic_planner_names();
ompl::base::PlannerPtr make_control_planner(const std::string& name,
                                            const ompl::control::SpaceInformationPtr& si,
                                            const PlannerParams& params = {});

// The parameters a planner accepts, with their current (default) values.
PlannerParams planner_parameters(const ompl::base::PlannerPtr& planner);

}  // namespace porthos::planning
