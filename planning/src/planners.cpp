#include "porthos/planning/planners.hpp"

#include "porthos/planning/ompl_support.hpp"
#include "porthos/planning/plan_request_error.hpp"

#include <algorithm>
#include <cctype>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <ompl/control/planners/est/EST.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/pdst/PDST.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/prm/SPARS.h>
#include <ompl/geometric/planners/prm/SPARStwo.h>
#include <ompl/geometric/planners/rlrt/BiRLRT.h>
#include <ompl/geometric/planners/rlrt/RLRT.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyLBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/stride/STRIDE.h>

namespace porthos::planning {

namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

namespace oc = ompl::control;
namespace og = ompl::geometric;
namespace ob = ompl::base;

namespace {

using Factory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

template <class P>
Factory make() {
  return [](const ob::SpaceInformationPtr& si) { return std::make_shared<P>(si); };
}

const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> planners = {
      {"RRTConnect", make<og::RRTConnect>()},
      {"RRT", make<og::RRT>()},
      {"PRM", make<og::PRM>()},
      {"KPIECE1", make<og::KPIECE1>()},
      {"EST", make<og::EST>()},
      {"BiEST", make<og::BiEST>()},
      {"ProjEST", make<og::ProjEST>()},
      {"BKPIECE1", make<og::BKPIECE1>()},
      {"LBKPIECE1", make<og::LBKPIECE1>()},
      {"SBL", make<og::SBL>()},
      {"STRIDE", make<og::STRIDE>()},
      {"LazyRRT", make<og::LazyRRT>()},
      {"BiTRRT", make<og::BiTRRT>()},
      {"TRRT", make<og::TRRT>()},
      {"LBTRRT", make<og::LBTRRT>()},
      {"LazyLBTRRT", make<og::LazyLBTRRT>()},
      {"RRTstar", make<og::RRTstar>()},
      {"InformedRRTstar", make<og::InformedRRTstar>()},
      {"RRTsharp", make<og::RRTsharp>()},
      {"RRTXstatic", make<og::RRTXstatic>()},
      {"PRMstar", make<og::PRMstar>()},
      {"LazyPRM", make<og::LazyPRM>()},
      {"LazyPRMstar", make<og::LazyPRMstar>()},
      {"SPARS", make<og::SPARS>()},
      {"SPARStwo", make<og::SPARStwo>()},
      {"FMT", make<og::FMT>()},
      {"BFMT", make<og::BFMT>()},
      // OMPL 1.5 renames (with a warning) the k-nearest BIT* variants made under these names.
      {"BITstar",
       [](const ob::SpaceInformationPtr& si) {
         return std::make_shared<og::BITstar>(si, "kBITstar");
       }},
      {"ABITstar",
       [](const ob::SpaceInformationPtr& si) {
         return std::make_shared<og::ABITstar>(si, "kABITstar");
       }},
      {"AITstar", make<og::AITstar>()},
      {"PDST", make<og::PDST>()},
      {"RLRT", make<og::RLRT>()},
      {"BiRLRT", make<og::BiRLRT>()},
  };
  return planners;
}

}  // namespace

const std::vector<std::string>& geometric_planner_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [name, factory] : registry()) out.push_back(name);
    return out;
  }();
  return names;
}

namespace {

void apply_params(const ob::PlannerPtr& planner, const std::string& name,
                  const PlannerParams& params) {
  for (const auto& [key, value] : params) {
    if (!planner->params().hasParam(key)) {
      throw std::invalid_argument("planner " + name + " has no parameter '" + key + "'");
    }
    bool accepted = false;
    try {
      accepted = planner->params().setParam(key, value);
    } catch (const std::exception&) {  // OMPL throws on values it cannot parse
      accepted = false;
    }
    if (!accepted) {
      throw std::invalid_argument("planner " + name + " refused " + key + " = '" + value + "'");
    }
  }
}

using ControlFactory = std::function<ob::PlannerPtr(const oc::SpaceInformationPtr&)>;

template <class P>
ControlFactory make_control() {
  return [](const oc::SpaceInformationPtr& si) { return std::make_shared<P>(si); };
}

const std::vector<std::pair<std::string, ControlFactory>>& control_registry() {
  static const std::vector<std::pair<std::string, ControlFactory>> planners = {
      {"RRT", make_control<oc::RRT>()},         {"EST", make_control<oc::EST>()},
      {"KPIECE1", make_control<oc::KPIECE1>()}, {"SST", make_control<oc::SST>()},
      {"PDST", make_control<oc::PDST>()},
  };
  return planners;
}

}  // namespace

std::string canonical_planner_name(const std::string& name, const std::vector<std::string>& names) {
  const auto lower = [](std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
  };
  const std::string wanted = lower(name);
  for (const auto& known : names) {
    if (lower(known) == wanted) return known;
  }
  return name;
}

ob::PlannerPtr make_geometric_planner(const std::string& name, const ob::SpaceInformationPtr& si,
                                      const PlannerParams& params) {
  for (const auto& [known, factory] : registry()) {
    if (known != name) continue;
    auto planner = factory(si);
    apply_params(planner, name, params);
    return planner;
  }
  throw std::invalid_argument("unknown planner '" + name + "'");
}

void check_geometric_planner(const std::string& name, const PlannerParams& params) {
  const auto known = std::find_if(registry().begin(), registry().end(),
                                  [&](const auto& entry) { return entry.first == name; });
  if (known == registry().end()) {
    throw PlanRequestError(ErrorCode::unknown_planner, "unknown planner '" + name + "' (known: " +
                                                           join(geometric_planner_names()) + ")");
  }
  static std::mutex mutex;
  static std::map<std::string, std::pair<ob::PlannerPtr, PlannerParams>> prototypes;
  std::lock_guard lock(mutex);
  auto& [planner, defaults] = prototypes[name];
  if (!planner) {
    OmplRun run(std::nullopt);  // never while a seeded run owns the seed generator
    auto space = std::make_shared<ob::RealVectorStateSpace>(1);
    ob::RealVectorBounds bounds(1);
    bounds.setLow(-1);
    bounds.setHigh(1);
    space->setBounds(bounds);
    planner = known->second(std::make_shared<ob::SpaceInformation>(space));
    defaults = planner_parameters(planner);
  }
  if (params.empty()) return;
  std::optional<PlanRequestError> refused;
  try {
    apply_params(planner, name, params);
  } catch (const std::invalid_argument& error) {
    refused.emplace(ErrorCode::invalid_parameter, error.what());
  }
  // Put the defaults back; some (e.g. BiTRRT's cost_threshold "inf") do not read back from their
  // own text, and then the prototype is made anew next time.
  for (const auto& [key, value] : params) {
    const auto it = defaults.find(key);
    bool restored = false;
    try {
      restored = it != defaults.end() && planner->params().setParam(key, it->second);
    } catch (const std::exception&) {
      restored = false;
    }
    if (!restored) {
      planner.reset();
      break;
    }
  }
  if (refused) throw *refused;
}

const std::vector<std::string>& kinodynamic_planner_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [name, factory] : control_registry()) out.push_back(name);
    return out;
  }();
  return names;
}

ob::PlannerPtr make_control_planner(const std::string& name, const oc::SpaceInformationPtr& si,
                                    const PlannerParams& params) {
  for (const auto& [known, factory] : control_registry()) {
    if (known != name) continue;
    auto planner = factory(si);
    apply_params(planner, name, params);
    return planner;
  }
  throw std::invalid_argument("unknown control planner '" + name + "'");
}

PlannerParams planner_parameters(const ob::PlannerPtr& planner) {
  PlannerParams out;
  std::map<std::string, std::string> values;
  planner->params().getParams(values);
  for (const auto& [key, value] : values) out[key] = value;
  return out;
}

}  // namespace porthos::planning
