// Whole-body planning (planning/whole_body_planner.hpp) on the real model: base and arm planned
// together, the base's part a motion a differential drive can follow, both timed on one clock.

#include <gtest/gtest.h>

#include <cmath>

#include "porthos/planning/kinematics.hpp"
#include "porthos/planning/whole_body_planner.hpp"
#include "test_support.hpp"
#include "world/planning_scene_builder.hpp"

using namespace porthos;

namespace {

planning::PlanningScenePtr planning_scene(const std::string& name) {
  sim::Simulation simulation{test::scene(name)};
  return world::build_planning_scene(test::snapshot(simulation), nullptr);
}

// The largest sideways speed (m/s) of the base along the timed trajectory: zero for a motion a
// differential drive can follow.
double max_sideways_speed(const planning::BaseTrajectory& t) {
  double worst = 0.0;
  for (std::size_t i = 1; i < t.time.size(); ++i) {
    const double dt = t.time[i] - t.time[i - 1];
    if (dt <= 0.0) continue;
    const double mid =
        t.poses[i - 1].theta + 0.5 * test::angle_difference(t.poses[i].theta, t.poses[i - 1].theta);
    const double dx = t.poses[i].x - t.poses[i - 1].x;
    const double dy = t.poses[i].y - t.poses[i - 1].y;
    worst = std::max(worst, std::abs(-dx * std::sin(mid) + dy * std::cos(mid)) / dt);
  }
  return worst;
}

}  // namespace

TEST(WholeBodyPlanning, AConfigurationGoalIsReachedByBaseAndArmOnOneClock) {
  const auto scene = planning_scene("empty");
  planning::WholeBodyPlanRequest request;
  const auto& arm = scene->robot->group("arm");
  std::vector<double> goal_arm(arm.size(), 0.0);
  goal_arm[1] = 0.4;  // shoulder_pitch
  goal_arm[3] = 0.9;  // elbow_pitch
  request.goal = planning::WholeBodyConfiguration{{1.2, 0.6, 1.5}, goal_arm};
  request.seed = 1;
  const auto result = planning::plan_whole_body(scene, request);
  ASSERT_TRUE(result.success) << result.error;
  EXPECT_TRUE(result.valid);
  ASSERT_TRUE(result.base);
  const auto& base = result.base->trajectory;
  ASSERT_EQ(base.time, result.arm_trajectory.time);  // one clock
  const auto end = base.poses.back();
  EXPECT_NEAR(end.x, 1.2, 1e-3);
  EXPECT_NEAR(end.y, 0.6, 1e-3);
  EXPECT_NEAR(test::angle_difference(end.theta, 1.5), 0.0, 1e-3);
  for (std::size_t k = 0; k < arm.size(); ++k) {
    EXPECT_NEAR(result.arm_trajectory.positions.back()[k], goal_arm[k], 1e-6);
  }
  EXPECT_LT(max_sideways_speed(base), 1e-6);
  for (const auto& twist : base.twists) {
    EXPECT_LE(std::abs(twist.v), request.base_limits.max_v + 1e-6);
    EXPECT_LE(std::abs(twist.omega), request.base_limits.max_omega + 1e-6);
  }
  EXPECT_NEAR(base.twists.front().v, 0.0, 1e-9);  // from rest
  EXPECT_NEAR(base.twists.back().v, 0.0, 1e-9);   // to rest
  EXPECT_GT(result.base_travel, std::hypot(1.2, 0.6) - 1e-6);
}

TEST(WholeBodyPlanning, AGripperPoseOutOfReachDrivesTheBaseThere) {
  const auto scene = planning_scene("two_tables");
  const auto* can = scene->find_object("can");
  ASSERT_NE(can, nullptr);
  planning::WholeBodyPoseGoal goal;
  goal.target = planning::Isometry::Identity();
  goal.target.translation() = can->pose.translation() + Eigen::Vector3d(0, 0, 0.15);
  goal.orientation = false;  // position only
  goal.position_tolerance = 0.005;
  planning::WholeBodyPlanRequest request;
  request.goal = goal;
  request.seed = 1;
  request.timeout = 20.0;
  const auto result = planning::plan_whole_body(scene, request);
  ASSERT_TRUE(result.success) << result.error;
  EXPECT_GT(result.base_travel, 0.3);  // the can is out of reach from the start
  const auto& robot = *scene->robot;
  planning::JointVector q = scene->current;
  const auto& arm = robot.group("arm");
  for (std::size_t k = 0; k < arm.size(); ++k)
    q[arm[k]] = result.arm_trajectory.positions.back()[k];
  const auto end = result.base->trajectory.poses.back();
  planning::Isometry root = planning::Isometry::Identity();
  root.translation() = Eigen::Vector3d(end.x, end.y, scene->base_pose.translation().z());
  root.linear() = Eigen::AngleAxisd(end.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d ee =
      root * planning::link_pose(robot, q, robot.end_effector()).translation();
  EXPECT_LT((ee - goal.target.translation()).norm(), 0.006);
  EXPECT_LT(max_sideways_speed(result.base->trajectory), 1e-6);
}

// With nothing around, the plane the base may use is the start and goal with a margin: for a
// pose goal, the goal the base placement chose, not the start alone.
TEST(WholeBodyPlanning, AGripperPoseFarOnAnOpenFloorIsReached) {
  const auto scene = planning_scene("empty");
  planning::WholeBodyPoseGoal goal;
  goal.target = planning::Isometry::Identity();
  goal.target.translation() = Eigen::Vector3d(2.5, 1.0, 0.5);
  goal.orientation = false;
  goal.position_tolerance = 0.005;
  planning::WholeBodyPlanRequest request;
  request.goal = goal;
  request.seed = 1;
  const auto result = planning::plan_whole_body(scene, request);
  ASSERT_TRUE(result.success) << result.error;
  EXPECT_GT(result.base_travel, 1.5);
  EXPECT_TRUE(planning::whole_body_path_clear(scene, result));
}

// PRM grows its roadmap while a second thread tries to connect the goal: both check states.
TEST(WholeBodyPlanning, AMultiThreadedPlannerChecksStatesSafely) {
  const auto scene = planning_scene("empty");
  planning::WholeBodyPlanRequest request;
  request.goal = planning::WholeBodyConfiguration{{1.0, -0.5, -0.8}, std::vector<double>(7, 0.0)};
  request.planner = "PRM";
  request.timeout = 5.0;
  request.seed = 2;
  const auto result = planning::plan_whole_body(scene, request);
  ASSERT_TRUE(result.success) << result.error;
  EXPECT_TRUE(result.valid);
  EXPECT_TRUE(planning::whole_body_path_clear(scene, result));
}

// The re-check an execution makes: a box put across the base's way after planning.
TEST(WholeBodyPlanning, APathIsNoLongerClearWithABoxAcrossIt) {
  const auto scene = planning_scene("empty");
  planning::WholeBodyPlanRequest request;
  request.goal = planning::WholeBodyConfiguration{{1.5, 0.0, 0.0}, std::vector<double>(7, 0.0)};
  request.seed = 1;
  const auto result = planning::plan_whole_body(scene, request);
  ASSERT_TRUE(result.success) << result.error;
  ASSERT_TRUE(planning::whole_body_path_clear(scene, result));
  auto blocked = std::make_shared<planning::PlanningScene>(*scene);
  const auto& middle = result.base->trajectory.poses[result.base->trajectory.poses.size() / 2];
  planning::WorldObject box{"box", planning::Isometry::Identity(), {}};
  box.pose.translation() = Eigen::Vector3d(middle.x, middle.y, 0.2);
  planning::Shape shape;
  shape.type = planning::Shape::Type::box;
  shape.size = {0.1, 0.1, 0.4};
  box.shapes.push_back(shape);
  blocked->objects.push_back(box);
  EXPECT_FALSE(planning::whole_body_path_clear(blocked, result));
}

TEST(WholeBodyPlanning, AGoalInCollisionIsRefusedBeforePlanning) {
  const auto scene = planning_scene("two_tables");
  const auto* can = scene->find_object("can");
  ASSERT_NE(can, nullptr);
  planning::WholeBodyPlanRequest request;
  const auto& c = can->pose.translation();
  request.goal = planning::WholeBodyConfiguration{{c.x(), c.y(), 0.0},
                                                  std::vector<double>(7, 0.0)};  // on the table
  EXPECT_THROW(planning::prepare_whole_body_plan(scene, request), planning::PlanRequestError);
}
