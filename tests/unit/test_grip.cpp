// The physical grasp on the real model: the fingers stop at contact and press with the grip
// force, and the can of table_pick is carried by the pads' friction alone (no weld).

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "porthos/planning/grasps.hpp"
#include "porthos/planning/ik.hpp"
#include "porthos/planning/shape_distance.hpp"
#include "test_support.hpp"
#include "world/planning_scene_builder.hpp"

using namespace porthos;

namespace {

// The lab's grasp of the can (porthos_moves.cpp, ROBOT.md section 8): link7 beside the can, the
// fingers pointing along world +x and closing along y.
planning::Isometry lab_grasp(double lift = 0.0) {
  planning::Isometry pose = planning::Isometry::Identity();
  pose.translation() = Eigen::Vector3d(0.41065, -0.189451, 0.472776 + lift);
  pose.linear() = Eigen::Quaterniond(0.0, 0.7071068, 0.7071068, 0.0).toRotationMatrix();
  return pose;
}

std::map<std::string, double> arm_joints_at(const model::Scene& scene,
                                            const planning::JointVector& seed,
                                            const planning::Isometry& link7) {
  const auto& robot = *scene.planning_robot;
  planning::IkRequest request;
  request.target = link7;
  const auto result = planning::solve_ik(robot, robot.group("arm"), seed, request);
  EXPECT_FALSE(result.solutions.empty()) << "no IK solution";
  std::map<std::string, double> joints;
  if (result.solutions.empty()) return joints;
  for (int v : robot.group("arm")) joints[robot.variables()[v].name] = result.solutions[0][v];
  return joints;
}

Eigen::Vector3d can_position(const sim::Simulation& simulation) {
  const mjModel& m = *simulation.scene().model;
  const int can = mj_name2id(&m, mjOBJ_BODY, "can");
  const mjtNum* p = simulation.data().xpos + 3 * can;
  return {p[0], p[1], p[2]};
}

Eigen::Vector3d tcp(const sim::StateSnapshot& s) {
  return {s.tcp_position[0], s.tcp_position[1], s.tcp_position[2]};
}

planning::Isometry body_pose(const sim::Simulation& simulation, const char* name) {
  const mjModel& m = *simulation.scene().model;
  const int body = mj_name2id(&m, mjOBJ_BODY, name);
  planning::Isometry pose = planning::Isometry::Identity();
  pose.translation() = Eigen::Map<const Eigen::Vector3d>(simulation.data().xpos + 3 * body);
  pose.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
      simulation.data().xmat + 9 * body);
  return pose;
}

// The can in link7's frame: what does not change while it is held without slipping.
planning::Isometry can_in_hand(const sim::Simulation& simulation) {
  return body_pose(simulation, "link7").inverse() * body_pose(simulation, "can");
}

// How far (m, and rad) the can has moved in the hand since `before`.
std::pair<double, double> slip(const sim::Simulation& simulation,
                               const planning::Isometry& before) {
  const planning::Isometry now = can_in_hand(simulation);
  return {(now.translation() - before.translation()).norm(),
          Eigen::AngleAxisd(before.linear().transpose() * now.linear()).angle()};
}

// The can's axis against the world's z (rad).
double can_tilt(const sim::Simulation& simulation) {
  const mjModel& m = *simulation.scene().model;
  const int can = mj_name2id(&m, mjOBJ_BODY, "can");
  return std::acos(std::clamp(simulation.data().xmat[9 * can + 8], -1.0, 1.0));
}

// The arm at the lab's grasp, fingers open around the can, everything settled.
std::unique_ptr<sim::Simulation> at_the_can() {
  auto simulation = std::make_unique<sim::Simulation>(test::scene("table_pick"));
  const auto state = test::snapshot(*simulation);
  auto joints = arm_joints_at(simulation->scene(), world::joint_vector(simulation->scene(), state),
                              lab_grasp());
  joints["claw_right"] = 0.017;
  joints["claw_left"] = -0.017;
  simulation->teleport(std::nullopt, joints);
  test::run(*simulation, 0.3);
  return simulation;
}

}  // namespace

TEST(Grip, TheLabsGraspPutsTheCanBetweenTheOpenFingers) {
  auto simulation = at_the_can();
  const auto state = test::snapshot(*simulation);
  const Eigen::Vector3d offset = can_position(*simulation) - tcp(state);
  EXPECT_LT(offset.head<2>().norm(), 0.005) << offset.transpose();
  EXPECT_TRUE(state.fingers[0].touching.empty() && state.fingers[1].touching.empty());
  EXPECT_FALSE(state.grasped);
}

TEST(Grip, ClosingStopsAtContactAndPressesWithTheGripForce) {
  auto simulation = at_the_can();
  simulation->apply(sim::GripperCommand{0.0, 2.0});
  test::run(*simulation, 1.5);
  const auto state = test::snapshot(*simulation);
  for (const auto& finger : state.fingers) {
    EXPECT_EQ(finger.touching, "can");
    EXPECT_TRUE(finger.pressing);
    EXPECT_NEAR(finger.normal_force, 2.0, 0.4);  // the pad's force, less the claw's friction
  }
  EXPECT_TRUE(state.grasped);
  EXPECT_EQ(state.holding, "can");
  EXPECT_NEAR(state.gripper_opening, 0.024, 0.002);  // the can's diameter
  const auto& claw = state.joints[simulation->scene().robot.claw_right_index()];
  EXPECT_NEAR(std::abs(claw.effort), 2.0, 0.1);  // the grip force, and a little centring
}

TEST(Grip, TheCanIsCarriedByFrictionAndLetGoOnOpening) {
  auto simulation = at_the_can();
  simulation->apply(sim::GripperCommand{0.0, sim::GripperCommand{}.force});
  test::run(*simulation, 1.5);
  const auto grasped = test::snapshot(*simulation);
  ASSERT_TRUE(grasped.grasped);
  const planning::Isometry in_hand = can_in_hand(*simulation);

  // Lift 10 cm at the arm's full speed, then hold for 5 s.
  sim::ArmTargetsCommand lift;
  lift.positions = arm_joints_at(simulation->scene(),
                                 world::joint_vector(simulation->scene(), grasped), lab_grasp(0.1));
  simulation->apply(lift);
  test::run(*simulation, 2.0);
  EXPECT_GT(can_position(*simulation).z(), 0.44 + 0.09);
  const auto [lift_slip, lift_turn] = slip(*simulation, in_hand);
  EXPECT_LT(lift_slip, 0.002);
  EXPECT_LT(lift_turn, 0.02);
  test::run(*simulation, 5.0);
  const auto held = test::snapshot(*simulation);
  EXPECT_TRUE(held.grasped);
  const auto [hold_slip, hold_turn] = slip(*simulation, in_hand);
  EXPECT_LT(hold_slip, 0.002) << "it slipped";
  EXPECT_LT(hold_turn, 0.02) << "it turned in the hand";

  // The planners carry it with the gripper while it is held.
  const auto attached = world::grasped_object(simulation->scene(), held);
  ASSERT_TRUE(attached.has_value());
  EXPECT_EQ(attached->name, "can");

  // Put it down where it was and let go: it stands there again.
  sim::ArmTargetsCommand lower;
  lower.positions = arm_joints_at(simulation->scene(),
                                  world::joint_vector(simulation->scene(), held), lab_grasp(0.002));
  simulation->apply(lower);
  test::run(*simulation, 2.0);
  simulation->apply(sim::GripperCommand{0.034, 3.0});
  test::run(*simulation, 1.5);
  const auto released = test::snapshot(*simulation);
  EXPECT_FALSE(released.grasped);
  EXPECT_TRUE(released.holding.empty());
  EXPECT_FALSE(world::grasped_object(simulation->scene(), released).has_value());
  EXPECT_NEAR(body_pose(*simulation, "can").translation().z(), 0.44, 0.003);
  EXPECT_LT(can_tilt(*simulation), 0.05);
}

TEST(Grip, ClosingOnNothingClosesTheFingers) {
  sim::Simulation simulation(test::scene("table_pick"));
  simulation.apply(sim::GripperCommand{0.034, 3.0});
  test::run(simulation, 2.5);
  simulation.apply(sim::GripperCommand{0.0, 3.0});
  test::run(simulation, 2.5);
  const auto state = test::snapshot(simulation);
  EXPECT_LT(state.gripper_opening, 0.002);
  EXPECT_FALSE(state.fingers[0].pressing || state.fingers[1].pressing);
  EXPECT_FALSE(state.grasped);
}

TEST(ShapeDistance, PointsOutsideAndInsideThePrimitives) {
  planning::Shape cylinder;
  cylinder.type = planning::Shape::Type::cylinder;
  cylinder.size = {0.012, 0.06, 0};
  planning::Isometry at = planning::Isometry::Identity();
  at.translation() = Eigen::Vector3d(0.48, -0.2, 0.44);
  EXPECT_DOUBLE_EQ(planning::point_to_shape_distance(cylinder, at, {0.48, -0.2, 0.45}), 0.0);
  EXPECT_NEAR(planning::point_to_shape_distance(cylinder, at, {0.48, -0.1, 0.44}), 0.088, 1e-12);
  EXPECT_NEAR(planning::point_to_shape_distance(cylinder, at, {0.48, -0.2, 0.54}), 0.04, 1e-12);
  planning::Shape box;
  box.size = {0.1, 0.2, 0.3};
  EXPECT_NEAR(planning::point_to_shape_distance(box, planning::Isometry::Identity(), {0.4, 0.6, 0}),
              0.5, 1e-12);
}

TEST(Grasps, AnUprightCanIsGraspedAroundItsAxisFacingTheArmFirst) {
  planning::WorldObject can{"can", planning::Isometry::Identity(), {}};
  can.pose.translation() = Eigen::Vector3d(0.48, -0.2, 0.44);
  planning::Shape cylinder;
  cylinder.type = planning::Shape::Type::cylinder;
  cylinder.size = {0.012, 0.06, 0};
  can.shapes.push_back(cylinder);
  const planning::GripperGeometry gripper;
  const Eigen::Vector3d shoulder(0.182, 0.0, 0.35);
  const auto set = planning::primitive_grasps(can, gripper, shoulder);
  ASSERT_EQ(set.grasps.size(), 24u);  // 16 around the axis, 8 from above
  EXPECT_TRUE(set.why_none.empty());
  // The first approaches along the shoulder-to-can direction (within half a 22.5 degree step).
  const Eigen::Vector3d facing = Eigen::Vector3d(0.48 - 0.182, -0.2, 0).normalized();
  EXPECT_GT(set.grasps.front().approach.dot(facing), std::cos(0.2));
  for (std::size_t i = 16; i < set.grasps.size(); ++i) {
    // From above, after every side grasp: the tool centre point on the axis 1.5 cm below the top,
    // the fingers pointing down, closing horizontally.
    const auto& grasp = set.grasps[i];
    EXPECT_EQ(grasp.kind, "top");
    const Eigen::Vector3d tcp = grasp.end_effector * gripper.tcp;
    EXPECT_NEAR((tcp - Eigen::Vector3d(0.48, -0.2, 0.485)).norm(), 0.0, 1e-9);
    EXPECT_NEAR(grasp.end_effector.linear().col(1).z(), -1.0, 1e-9);
    EXPECT_NEAR(grasp.end_effector.linear().col(0).z(), 0.0, 1e-9);
    EXPECT_NEAR(grasp.approach.z(), -1.0, 1e-12);
    EXPECT_NEAR(grasp.end_effector.linear().determinant(), 1.0, 1e-9);
  }
  for (std::size_t i = 0; i < 16; ++i) {
    const auto& grasp = set.grasps[i];
    EXPECT_EQ(grasp.kind, "side");
    // The tool centre point is on the can's axis, 3.3 cm above its centre; fingers horizontal.
    const Eigen::Vector3d tcp = grasp.end_effector * gripper.tcp;
    EXPECT_NEAR((tcp - Eigen::Vector3d(0.48, -0.2, 0.473)).norm(), 0.0, 1e-9);
    EXPECT_NEAR(grasp.end_effector.linear().col(1).z(), 0.0, 1e-9);
    EXPECT_NEAR(grasp.end_effector.linear().col(0).z(), 0.0, 1e-9);
    EXPECT_NEAR(grasp.width, 0.024, 1e-12);
  }
  // The lab's grasp is the one along world +x: link7 at (0.41065, -0.189451, 0.472776).
  const auto along_x = std::find_if(set.grasps.begin(), set.grasps.end(),
                                    [](const auto& g) { return g.approach.x() > 0.999; });
  ASSERT_NE(along_x, set.grasps.end());
  EXPECT_LT(
      (along_x->end_effector.translation() - Eigen::Vector3d(0.41065, -0.189451, 0.472776)).norm(),
      0.004);  // the lab put the pads 3 mm short of the axis
}

TEST(Grasps, WhatTheJawCannotHoldSaysWhy) {
  planning::WorldObject wide{"can", planning::Isometry::Identity(), {}};
  planning::Shape cylinder;
  cylinder.type = planning::Shape::Type::cylinder;
  cylinder.size = {0.03, 0.06, 0};
  wide.shapes.push_back(cylinder);
  const auto set = planning::primitive_grasps(wide, {}, Eigen::Vector3d::Zero());
  EXPECT_TRUE(set.grasps.empty());
  EXPECT_NE(set.why_none.find("60 mm wide"), std::string::npos) << set.why_none;
  planning::WorldObject box{"box", planning::Isometry::Identity(), {}};
  planning::Shape slab;
  slab.size = {0.01, 0.05, 0.05};  // 2 cm thick: held across x only, from both sides along y
  box.shapes.push_back(slab);
  const auto faces = planning::primitive_grasps(box, {}, Eigen::Vector3d(-1, 0, 0));
  ASSERT_EQ(faces.grasps.size(), 2u);
  for (const auto& grasp : faces.grasps) {
    EXPECT_NEAR(std::abs(grasp.approach.y()), 1.0, 1e-9);
    EXPECT_NEAR(grasp.width, 0.02, 1e-12);
  }
}
