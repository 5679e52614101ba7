#include "motion/base_defaults.hpp"

#include <algorithm>

namespace porthos::motion {

planning::BasePlanRequest default_base_plan(const planning::Pose2D& goal,
                                            const model::DriveLimits& limits) {
  planning::BasePlanRequest r;
  r.goal = goal;
  r.max_v = limits.max_v;
  r.max_omega = std::min(r.max_omega, limits.max_omega);
  r.collision.objects = true;
  r.collision.octomap = false;
  r.collision.padding = 0.02;
  r.limits.max_v = r.max_v;
  r.limits.max_omega = r.max_omega;
  r.limits.max_accel = kBaseTimingShare * limits.max_accel;
  r.limits.max_alpha = kBaseTimingShare * limits.max_alpha;
  return r;
}

BaseExecutionRequest default_base_execution(std::shared_ptr<const planning::BasePlanResult> plan,
                                            const model::DriveLimits& limits) {
  BaseExecutionRequest out;
  execution::BaseExecutionSettings& s = out.settings;
  s.goal = plan->goal;
  s.max_v = limits.max_v;
  s.max_omega = limits.max_omega;
  s.timeout = plan->trajectory.duration() + 3.0 * static_cast<double>(plan->path.size()) + 30.0;
  out.plan = std::move(plan);
  return out;
}

}  // namespace porthos::motion
