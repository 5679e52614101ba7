#include "routes/arm_requests.hpp"

#include <algorithm>

#include "porthos/api/error.hpp"
#include "porthos/planning/kinematics.hpp"

namespace porthos::routes {

namespace {

Eigen::Quaterniond quaternion(const std::array<double, 4>& xyzw) {
  return Eigen::Quaterniond(xyzw[3], xyzw[0], xyzw[1], xyzw[2]).normalized();
}

// The waypoints in the robot's root frame: world and base poses as given, tool offsets from the
// gripper's pose now; a waypoint without an orientation keeps the one before it.
planning::CartesianGoal cartesian_goal(const api::CartesianSpec& spec,
                                       const planning::PlanningScene& scene) {
  planning::CartesianGoal goal;
  goal.step = spec.step;
  goal.max_joint_jump = spec.max_joint_jump;
  goal.avoid_collisions = spec.avoid_collisions;
  goal.min_fraction = spec.min_fraction;
  const auto& robot = *scene.robot;
  const planning::Isometry start = planning::link_pose(robot, scene.current, robot.end_effector());
  Eigen::Matrix3d previous = start.linear();
  for (const auto& waypoint : spec.waypoints) {
    const Eigen::Vector3d p(waypoint.position[0], waypoint.position[1], waypoint.position[2]);
    planning::Isometry pose = planning::Isometry::Identity();
    switch (spec.frame) {
      case api::CartesianFrame::tool:
        pose.translation() = start * p;
        pose.linear() = waypoint.orientation
                            ? Eigen::Matrix3d(start.linear() *
                                              quaternion(*waypoint.orientation).toRotationMatrix())
                            : previous;
        break;
      case api::CartesianFrame::world:
        pose.translation() = scene.base_pose.inverse() * p;
        pose.linear() = waypoint.orientation
                            ? Eigen::Matrix3d(scene.base_pose.linear().transpose() *
                                              quaternion(*waypoint.orientation).toRotationMatrix())
                            : previous;
        break;
      case api::CartesianFrame::base:
        pose.translation() = p;
        pose.linear() =
            waypoint.orientation ? quaternion(*waypoint.orientation).toRotationMatrix() : previous;
        break;
    }
    previous = pose.linear();
    goal.waypoints.push_back(pose);
  }
  return goal;
}

}  // namespace

planning::CollisionOptions collision_options(const api::CollisionSpec& spec) {
  planning::CollisionOptions options;
  options.objects = spec.sources != CollisionSources::octomap;
  options.octomap = spec.sources != CollisionSources::objects;
  options.padding = spec.padding;
  return options;
}

planning::Isometry pose_in_root(const api::PoseSpec& pose, const planning::PlanningScene& scene) {
  planning::Isometry target = planning::Isometry::Identity();
  target.translation() = Eigen::Vector3d(pose.position[0], pose.position[1], pose.position[2]);
  target.linear() = quaternion(pose.orientation).toRotationMatrix();
  return pose.frame == Frame::world ? scene.base_pose.inverse() * target : target;
}

planning::JointVector with_joints(const planning::PlanningScene& scene,
                                  const std::map<std::string, double>& joints,
                                  const std::vector<int>& allowed) {
  planning::JointVector q = scene.current;
  for (const auto& [name, value] : joints) {
    const int v = scene.robot->variable_index(name);
    if (v < 0 || std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      std::string known;
      for (int a : allowed) known += (known.empty() ? "" : ", ") + scene.robot->variables()[a].name;
      throw Error(ErrorCode::unknown_joint,
                  "unknown joint '" + name + "' for this group (its joints: " + known + ")");
    }
    q[v] = value;
  }
  return q;
}

planning::ArmPlanRequest arm_plan_request(const api::PlanRequest& request,
                                          const planning::PlanningScene& scene) {
  planning::ArmPlanRequest out;
  out.group = "arm";
  const auto& vars = scene.robot->group(out.group);
  if (request.cartesian) {
    out.goal = cartesian_goal(*request.cartesian, scene);
  } else if (request.joints) {
    const auto q = with_joints(scene, *request.joints, vars);
    planning::JointGoal goal;
    for (int v : vars) goal.positions.push_back(q[v]);
    out.goal = goal;
  } else if (request.pose) {
    planning::PoseGoal goal;
    goal.target = pose_in_root(*request.pose, scene);
    goal.position_tolerance = request.pose->position_tolerance;
    goal.orientation_tolerance = request.pose->orientation_tolerance;
    goal.orientation = request.pose->orientation_given;
    out.goal = goal;
  } else {
    throw Error(ErrorCode::invalid_goal, "the arm takes a 'joints' or 'pose' goal");
  }
  out.planner = request.planner.empty() ? "RRTConnect" : request.planner;
  out.params = request.params;
  out.timeout = request.timeout;
  out.seed = request.seed;
  out.collision = collision_options(request.collision);
  if (request.path_constraint) {
    planning::OrientationConstraint constraint;
    // The planner measures the gripper's orientation in the world: express the constraint there.
    Eigen::Matrix3d rotation = quaternion(request.path_constraint->orientation).toRotationMatrix();
    if (request.path_constraint->frame == Frame::base)
      rotation = scene.base_pose.linear() * rotation;
    constraint.orientation = Eigen::Quaterniond(rotation);
    const auto& t = request.path_constraint->tolerance;
    constraint.tolerance = Eigen::Vector3d(t[0], t[1], t[2]);
    out.path_constraint = constraint;
  }
  out.velocity_scale = request.velocity_scale;
  out.acceleration_scale = request.acceleration_scale;
  out.simplify_timeout = request.simplify_timeout;
  return out;
}

}  // namespace porthos::routes
