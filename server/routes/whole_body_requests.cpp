#include "routes/whole_body_requests.hpp"

#include "motion/base_defaults.hpp"
#include "routes/arm_requests.hpp"

namespace porthos::routes {

planning::WholeBodyPlanRequest whole_body_plan_request(const api::PlanRequest& request,
                                                       const planning::PlanningScene& scene,
                                                       const model::DriveLimits& drive) {
  planning::WholeBodyPlanRequest out;
  const auto& arm = scene.robot->group("arm");
  if (request.pose) {
    planning::WholeBodyPoseGoal goal;
    goal.target = scene.base_pose * pose_in_root(*request.pose, scene);
    goal.position_tolerance = request.pose->position_tolerance;
    goal.orientation_tolerance = request.pose->orientation_tolerance;
    goal.orientation = request.pose->orientation_given;
    out.goal = goal;
  } else if (request.pose2d) {
    const auto q =
        with_joints(scene, request.joints.value_or(std::map<std::string, double>{}), arm);
    planning::WholeBodyConfiguration goal{
        {request.pose2d->x, request.pose2d->y, request.pose2d->theta}, {}};
    for (int v : arm) goal.arm.push_back(q[v]);
    out.goal = goal;
  } else {
    throw Error(ErrorCode::invalid_goal,
                "a whole_body goal is a 'pose2d' (with 'joints' for the arm, optional) or a "
                "gripper 'pose'");
  }
  out.planner = request.planner.empty() ? "RRTConnect" : request.planner;
  out.params = request.params;
  out.timeout = request.timeout;
  out.seed = request.seed;
  out.collision = collision_options(request.collision);
  out.velocity_scale = request.velocity_scale;
  out.acceleration_scale = request.acceleration_scale;
  out.base_limits = motion::default_base_plan({}, drive).limits;
  return out;
}

}  // namespace porthos::routes
