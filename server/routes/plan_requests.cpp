#include "routes/plan_requests.hpp"

#include <string>
#include <utility>
#include <vector>

#include "routes/arm_requests.hpp"
#include "routes/base_requests.hpp"
#include "routes/whole_body_requests.hpp"

namespace porthos::routes {

namespace {

// Fields of POST /v1/plan that only one group reads: given for the other, they would be ignored
// silently (and a job would keep them), so they are refused.
void refuse_fields_of_other_groups(const api::Json& body, MotionGroup group) {
  static const std::vector<std::pair<const char*, MotionGroup>> kOwnFields = {
      {"base", MotionGroup::base},
      {"cartesian", MotionGroup::arm},
      {"path_constraint", MotionGroup::arm},
      {"velocity_scale", MotionGroup::arm},
      {"acceleration_scale", MotionGroup::arm},
      {"simplify_timeout", MotionGroup::arm}};
  for (const auto& [field, owner] : kOwnFields) {
    if (body.contains(field) && owner != group) {
      throw Error(ErrorCode::wrong_group, "'" + std::string(field) + "' applies to " +
                                              std::string(to_string(owner)) + " plans, not " +
                                              std::string(to_string(group)) + " plans");
    }
  }
}

}  // namespace

api::PlanRequest parse_plan_body(const api::Json& body) {
  auto spec = api::parse_plan(body);
  refuse_fields_of_other_groups(body, spec.group);
  if (spec.group != MotionGroup::arm) return spec;
  if (spec.pose2d) {
    throw Error(ErrorCode::invalid_goal, "'pose2d' goals are for the base (group 'base')");
  }
  if (spec.cartesian) {
    for (const char* field : {"planner", "params", "path_constraint", "simplify_timeout"}) {
      if (body.contains(field)) {
        throw Error(ErrorCode::invalid_request,
                    "'" + std::string(field) +
                        "' does not apply to a Cartesian path (its waypoints fix it)");
      }
    }
  }
  return spec;
}

PlannerRequest planner_request(const api::PlanRequest& spec, const api::Json& body,
                               const planning::PlanningScene& scene,
                               const model::DriveLimits& drive) {
  switch (spec.group) {
    case MotionGroup::arm:
      return arm_plan_request(spec, scene);
    case MotionGroup::base:
      return base_plan_request(spec, body, drive);
    case MotionGroup::whole_body:
      return whole_body_plan_request(spec, scene, drive);
  }
  throw Error(ErrorCode::internal, "unknown motion group");
}

}  // namespace porthos::routes
