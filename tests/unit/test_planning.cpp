// The planning library on the real robot model: kinematics against MuJoCo, the ACM, IK,
// collision checking against primitives and an OctoMap, time parameterisation, every planner.

#include <gtest/gtest.h>

#include <fcl/geometry/octree/octree.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

#include <atomic>
#include <cmath>
#include <random>
#include <thread>

#include "fcl_geometry.hpp"
#include "porthos/planning/arm_planner.hpp"
#include "porthos/planning/base_collision.hpp"
#include "porthos/planning/ik.hpp"
#include "porthos/planning/kinematics.hpp"
#include "porthos/planning/planners.hpp"
#include "porthos/planning/robot_model_mujoco.hpp"
#include "porthos/planning/swept_path.hpp"
#include "porthos/planning/trajectory.hpp"
#include "porthos/planning/urdf.hpp"
#include "test_support.hpp"

using namespace porthos;
using namespace porthos::planning;

namespace {

std::shared_ptr<const RobotModel> robot_model() {
  static const auto model =
      std::make_shared<const RobotModel>(robot_model_from_mujoco(*test::scene()->model));
  return model;
}

std::shared_ptr<const AllowedCollisionMatrix> acm() {
  static const auto matrix =
      std::make_shared<const AllowedCollisionMatrix>(compute_acm(*robot_model()));
  return matrix;
}

Isometry translation(double x, double y, double z) {
  Isometry t = Isometry::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

WorldObject box_object(const std::string& name, Eigen::Vector3d centre, Eigen::Vector3d half) {
  WorldObject object{name, translation(centre.x(), centre.y(), centre.z()), {}};
  Shape shape;
  shape.type = Shape::Type::box;
  shape.size = half;
  object.shapes.push_back(shape);
  return object;
}

// table_can's table and can as known objects.
PlanningScenePtr table_scene(JointVector current = {}) {
  auto scene = std::make_shared<PlanningScene>();
  scene->robot = robot_model();
  scene->acm = acm();
  scene->current = current.empty() ? robot_model()->default_positions() : current;
  scene->objects.push_back(box_object("table", {0.7, 0, 0.19}, {0.375, 1.0, 0.19}));
  WorldObject can{"can", translation(0.48, 0, 0.44), {}};
  Shape cylinder;
  cylinder.type = Shape::Type::cylinder;
  cylinder.size = {0.03, 0.06, 0};
  can.shapes.push_back(cylinder);
  scene->objects.push_back(can);
  return scene;
}

JointVector random_arm(std::mt19937& rng) {
  const auto& robot = *robot_model();
  JointVector q = robot.default_positions();
  for (int v : robot.group("arm")) {
    const auto& l = robot.variables()[v].limits;
    q[v] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
  }
  return q;
}

// The thesis benchmark's gripper orientation: fingers forward, opening vertically.
Isometry thesis_pose(double x, double y, double z) {
  Isometry t = translation(x, y, z);
  t.linear() = Eigen::Quaterniond(-0.5, -0.5, -0.5, 0.5).toRotationMatrix();  // w x y z
  return t;
}

// The robot in a world of this OctoMap alone (a test may add objects).
std::shared_ptr<PlanningScene> octomap_scene(std::shared_ptr<octomap::OcTree> octree) {
  auto scene = std::make_shared<PlanningScene>();
  scene->robot = robot_model();
  scene->acm = acm();
  scene->current = robot_model()->default_positions();
  scene->octree = std::move(octree);
  return scene;
}

// An OctoMap of `count` random voxels in the arm's reach, none within `shoulder_clearance` of
// the shoulder (the links that turn in place there would always collide with them).
std::shared_ptr<octomap::OcTree> random_voxels(std::mt19937& rng, int count,
                                               double shoulder_clearance) {
  auto octree = std::make_shared<octomap::OcTree>(0.03);
  std::uniform_real_distribution<double> x(-0.2, 0.8), y(-0.6, 0.6), z(0.3, 1.0);
  const auto& robot = *robot_model();
  // A vector, not an expression of the temporary pose.
  const Eigen::Vector3d shoulder =
      link_pose(robot, robot.default_positions(), robot.link_index("link1")).translation();
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d at;
    at.x() = x(rng);  // one draw per statement: the same voxels with every compiler
    at.y() = y(rng);
    at.z() = z(rng);
    if ((at - shoulder).norm() > shoulder_clearance)
      octree->updateNode(at.x(), at.y(), at.z(), true);
  }
  octree->updateInnerOccupancy();
  return octree;
}

}  // namespace

TEST(Planning, RobotModelFromMujoco) {
  const auto& robot = *robot_model();
  EXPECT_EQ(robot.links().front().name, "base_link");
  EXPECT_EQ(robot.links()[robot.end_effector()].name, "link7");
  ASSERT_EQ(robot.group("arm").size(), 7u);
  EXPECT_EQ(robot.variables()[robot.group("arm")[0]].name, "shoulder_base");
  EXPECT_EQ(robot.group("gripper").size(), 2u);
  const auto& pitch = robot.variables()[robot.variable_index("shoulder_pitch")].limits;
  EXPECT_DOUBLE_EQ(pitch.upper, 1.4835);
  EXPECT_DOUBLE_EQ(pitch.velocity, 6.16);
  EXPECT_DOUBLE_EQ(pitch.effort, 5.88);
  EXPECT_FALSE(robot.variables()[robot.variable_index("front_left_wheel")].limits.bounded);
  EXPECT_EQ(robot.links()[robot.link_index("link1")].shapes.size(), 3u);
}

TEST(Planning, ForwardKinematicsMatchesMujoco) {
  const auto scene = test::scene();
  const mjModel& m = *scene->model;
  auto data = model::make_data(m);
  const auto& robot = *robot_model();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    JointVector q = random_arm(rng);
    q[robot.variable_index("claw_right")] = 0.01;
    mj_resetData(&m, data.get());
    for (std::size_t v = 0; v < q.size(); ++v) {
      const int joint = mj_name2id(&m, mjOBJ_JOINT, robot.variables()[v].name.c_str());
      data->qpos[m.jnt_qposadr[joint]] = q[v];
    }
    mj_kinematics(&m, data.get());
    const auto poses = forward_kinematics(robot, q);
    const int base = mj_name2id(&m, mjOBJ_BODY, "base_link");
    Isometry world_base = Isometry::Identity();
    world_base.translation() = Eigen::Vector3d(data->xpos + 3 * base);
    for (std::size_t l = 0; l < robot.links().size(); ++l) {
      const int body = mj_name2id(&m, mjOBJ_BODY, robot.links()[l].name.c_str());
      const Eigen::Vector3d mj(data->xpos + 3 * body);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rot(data->xmat +
                                                                               9 * body);
      const Isometry ours = world_base * poses[l];
      ASSERT_LT((ours.translation() - mj).norm(), 1e-9) << robot.links()[l].name;
      ASSERT_LT((ours.linear() - rot).norm(), 1e-9) << robot.links()[l].name;
    }
  }
}

TEST(Planning, PlaceLinkTurnsAboutEveryAxisAsTheGeneralRotation) {
  // place_link turns about a coordinate axis without building a rotation: each signed axis, and
  // a skewed one (the general path), must give parent * origin * AngleAxis(q, axis).
  Isometry parent = Isometry::Identity();
  parent.linear() =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  parent.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  Link link;
  link.parent = 0;
  link.variable = 0;
  link.joint_type = JointType::revolute;
  link.origin.linear() = Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  link.origin.translation() = Eigen::Vector3d(0.02, 0.0, 0.05);
  std::vector<Eigen::Vector3d> axes;
  for (int k = 0; k < 3; ++k) {
    axes.push_back(Eigen::Vector3d::Unit(k));
    axes.push_back(-Eigen::Vector3d::Unit(k));
  }
  axes.push_back(Eigen::Vector3d(1, 0, 0.0026969).normalized());
  for (const auto& axis : axes) {
    link.axis = axis;
    for (const double q : {-2.5, -0.3, 0.0, 1.1}) {
      Isometry placed;
      place_link(link, parent, JointVector{q}, placed);
      const Isometry expected = parent * link.origin * Eigen::AngleAxisd(q, axis);
      EXPECT_LT((placed.linear() - expected.linear()).norm(), 1e-12)
          << axis.transpose() << " " << q;
      EXPECT_LT((placed.translation() - expected.translation()).norm(), 1e-12);
    }
  }
}

TEST(Planning, JacobianMatchesFiniteDifferences) {
  const auto& robot = *robot_model();
  std::mt19937 rng(5);
  const auto& arm = robot.group("arm");
  for (int trial = 0; trial < 10; ++trial) {
    const JointVector q = random_arm(rng);
    const auto j = jacobian(robot, q, robot.end_effector(), arm);
    const Isometry p0 = link_pose(robot, q, robot.end_effector());
    for (std::size_t k = 0; k < arm.size(); ++k) {
      JointVector dq = q;
      dq[arm[k]] += 1e-6;
      const Isometry p1 = link_pose(robot, dq, robot.end_effector());
      const Eigen::Vector3d linear = (p1.translation() - p0.translation()) / 1e-6;
      const Eigen::Vector3d angular = rotation_error(p0.linear(), p1.linear()) / 1e-6;
      EXPECT_LT((linear - j.block<3, 1>(0, k)).norm(), 1e-5);
      EXPECT_LT((angular - j.block<3, 1>(3, k)).norm(), 1e-5);
    }
  }
}

TEST(Planning, AllowedCollisionMatrixFollowsTheSetupAssistantRules) {
  const auto& robot = *robot_model();
  const auto& matrix = *acm();
  const auto idx = [&](const char* name) { return robot.link_index(name); };
  using Reason = AllowedCollisionMatrix::Reason;
  EXPECT_EQ(matrix.reason(idx("link3"), idx("link4")), Reason::adjacent);
  EXPECT_EQ(matrix.reason(idx("link7"), idx("claw1")), Reason::adjacent);
  // Parts of the base never move relative to each other.
  EXPECT_EQ(matrix.reason(idx("suporte"), idx("kinect_link")), Reason::never);
  // The gripper can reach the tower and the wheels: those pairs stay checked.
  EXPECT_FALSE(matrix.allowed(idx("link7"), idx("suporte")));
  EXPECT_FALSE(matrix.allowed(idx("claw1"), idx("front_left_wheel_link")));
  EXPECT_GT(matrix.count(Reason::never), 50u);
  // Sampling never saw a rear wheel touch link6, but they do (below): a pair that came close is
  // not marked "never".
  EXPECT_FALSE(matrix.allowed(idx("rear_left_wheel_link"), idx("link6")));
  EXPECT_FALSE(matrix.allowed(idx("rear_right_wheel_link"), idx("link6")));
}

TEST(Planning, SelfCollisionsTheSamplesMissedAreStillCaught) {
  // The arm reaching down beside the base: the gripper touches a wheel and nothing else, so no
  // other contact can mask the pair (found by random search with the checker).
  auto scene = std::make_shared<PlanningScene>();
  scene->robot = robot_model();
  scene->acm = acm();
  scene->current = robot_model()->default_positions();
  JointVector q = scene->current;
  const std::map<std::string, double> reach_down = {
      {"shoulder_base", -1.200}, {"shoulder_pitch", -1.410}, {"shoulder_yaw", -0.219},
      {"elbow_pitch", -1.213},   {"wrist_roll", 0.327},      {"wrist_yaw", 0.092},
      {"wrist_pitch", 0.521}};
  for (const auto& [name, value] : reach_down) q[robot_model()->variable_index(name)] = value;
  CollisionOptions options;
  options.objects = false;
  options.octomap = false;
  CollisionChecker checker(scene, options);
  const auto contacts = checker.contacts(q, 64);
  bool wheel = false;
  for (const auto& c : contacts) {
    wheel = wheel || (c.first.find("wheel") != std::string::npos) ||
            (c.second.find("wheel") != std::string::npos);
  }
  EXPECT_FALSE(checker.valid(q));
  std::string names;
  for (const auto& c : contacts) names += c.first + "/" + c.second + " ";
  EXPECT_TRUE(wheel) << "no wheel among " << contacts.size() << " contacts: " << names;
}

TEST(Planning, CollisionsAgainstPrimitives) {
  const auto scene = table_scene();
  CollisionOptions options;
  options.moving_variables = robot_model()->group("arm");
  CollisionChecker checker(scene, options);
  const auto& robot = *robot_model();
  EXPECT_TRUE(checker.valid(scene->current));  // standing up, clear of the table
  JointVector down = scene->current;
  down[robot.variable_index("shoulder_pitch")] = 1.2;  // arm bent forward and down into the table
  down[robot.variable_index("elbow_pitch")] = 1.2;
  EXPECT_FALSE(checker.valid(down));
  const auto contacts = checker.contacts(down);
  ASSERT_FALSE(contacts.empty());
  EXPECT_TRUE(std::any_of(contacts.begin(), contacts.end(),
                          [](const Contact& c) { return c.second == "object:table"; }));
  const auto clear = checker.clearance(scene->current);
  EXPECT_GT(clear.distance, 0.0);
  EXPECT_LT(checker.clearance(down).distance, 1e-9);
  // Self-collision: the gripper folded back into the tower.
  JointVector back = scene->current;
  back[robot.variable_index("shoulder_pitch")] = -1.4;
  back[robot.variable_index("elbow_pitch")] = -1.2;
  CollisionOptions self_only = options;
  self_only.objects = false;
  CollisionChecker self_checker(scene, self_only);
  EXPECT_FALSE(self_checker.valid(back));
}

TEST(Planning, TheFloorPlaneIsAnObstacle) {
  auto scene = std::make_shared<PlanningScene>();
  scene->robot = robot_model();
  scene->acm = acm();
  scene->current = robot_model()->default_positions();
  WorldObject floor{"floor", Isometry::Identity(), {}};
  Shape plane;
  plane.type = Shape::Type::plane;
  floor.shapes.push_back(plane);
  scene->objects.push_back(floor);
  CollisionOptions options;
  options.moving_variables = robot_model()->group("arm");
  options.self = false;
  CollisionChecker checker(scene, options);
  EXPECT_TRUE(checker.valid(scene->current));  // the wheels touch it, but they do not move
  // Lowering the whole robot 0.5 m sinks the arm's base into the floor.
  auto sunk = std::make_shared<PlanningScene>(*scene);
  sunk->base_pose = translation(0, 0, -0.5);
  CollisionChecker sunk_checker(sunk, options);
  EXPECT_FALSE(sunk_checker.valid(sunk->current));
  EXPECT_EQ(sunk_checker.contacts(sunk->current).front().second, "object:floor");
}

TEST(Planning, CollisionsAgainstAnOctomap) {
  auto octree = std::make_shared<octomap::OcTree>(0.03);
  for (double x = 0.35; x <= 1.0; x += 0.015) {  // a table top of voxels at z = 0.37
    for (double y = -0.5; y <= 0.5; y += 0.015) octree->updateNode(x, y, 0.37, true);
  }
  octree->updateInnerOccupancy();
  auto scene = octomap_scene(octree);
  CollisionOptions options;
  options.moving_variables = robot_model()->group("arm");
  options.self = false;  // the world only
  CollisionChecker checker(scene, options);
  EXPECT_TRUE(checker.valid(scene->current));
  JointVector down = scene->current;
  down[robot_model()->variable_index("shoulder_pitch")] = 1.2;
  down[robot_model()->variable_index("elbow_pitch")] = 1.2;
  EXPECT_FALSE(checker.valid(down));
  const auto contacts = checker.contacts(down);
  ASSERT_FALSE(contacts.empty());
  EXPECT_EQ(contacts.front().second, "octomap");
  CollisionOptions objects_only = options;
  objects_only.octomap = false;
  CollisionChecker blind(scene, objects_only);
  EXPECT_TRUE(blind.valid(down));  // the source selection really selects
}

// The checker proves most parts apart with boxes and asks FCL only where they may touch; its
// answers must still be FCL's. contacts() asks FCL alone (the OcTree itself, every self pair), so
// the two agree on every configuration, colliding or not.
TEST(Planning, BoxProofsLeaveEveryAnswerToFcl) {
  std::mt19937 random(7);
  auto scene = octomap_scene(random_voxels(random, 100, 0.2));
  CollisionOptions options;
  options.moving_variables = robot_model()->group("arm");
  options.padding = 0.012;
  CollisionChecker checker(scene, options);
  const auto& robot = *robot_model();
  int colliding = 0;
  const int trials = 1500;
  for (int t = 0; t < trials; ++t) {
    JointVector q = scene->current;
    for (int v : options.moving_variables) {
      const auto& limits = robot.variables()[v].limits;
      q[v] = std::uniform_real_distribution<double>(limits.lower, limits.upper)(random);
    }
    const bool valid = checker.valid(q);
    ASSERT_EQ(valid, checker.contacts(q, 1).empty()) << "trial " << t;
    colliding += valid ? 0 : 1;
  }
  // Both answers are common, so the agreement means something.
  EXPECT_GT(colliding, trials / 5);
  EXPECT_LT(colliding, trials * 4 / 5);
}

// A checker told that only the arm moves poses only the arm's parts and keeps the standing
// parts' boxes from its last full pose: its self-collision answers (the arm against the base and
// the Kinect included) must be those of a checker that poses the whole robot every time, before
// and after the base moves. (Against the world they differ by design: standing parts are not
// checked there.)
TEST(Planning, ArmOnlyCheckerAnswersAsTheWholeRobotChecker) {
  const auto scene = table_scene();  // its objects are not checked: self collisions only
  const auto& robot = *robot_model();
  CollisionOptions arm_only;
  arm_only.moving_variables = robot.group("arm");
  arm_only.objects = false;
  arm_only.octomap = false;
  CollisionOptions whole_robot = arm_only;
  whole_robot.moving_variables.clear();
  CollisionChecker arm_checker(scene, arm_only);
  CollisionChecker whole_checker(scene, whole_robot);
  std::mt19937 random(13);
  int colliding = 0;
  const int trials = 1200;
  for (int t = 0; t < trials; ++t) {
    if (t == trials / 2) {
      Isometry base = scene->base_pose;
      base.translation() += Eigen::Vector3d(0.05, -0.03, 0.0);
      base.rotate(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
      arm_checker.set_base_pose(base);
      whole_checker.set_base_pose(base);
    }
    JointVector q = scene->current;
    for (int v : arm_only.moving_variables) {
      const auto& limits = robot.variables()[v].limits;
      q[v] = std::uniform_real_distribution<double>(limits.lower, limits.upper)(random);
    }
    const bool valid = arm_checker.valid(q);
    ASSERT_EQ(valid, whole_checker.valid(q)) << "trial " << t;
    ASSERT_EQ(arm_checker.contacts(q, 8).size(), whole_checker.contacts(q, 8).size())
        << "trial " << t;
    colliding += valid ? 0 : 1;
  }
  // Both answers are common, so the agreement means something.
  EXPECT_GT(colliding, trials / 20);
  EXPECT_LT(colliding, trials * 19 / 20);
}

// world_clearance finds the OctoMap's nearest cell in the voxel grid: the distance FCL's own
// OcTree query gives, for every moving part, near the map or far from it.
TEST(Planning, GridClearanceIsTheOctreesDistance) {
  std::mt19937 rng(5);
  const auto octree = random_voxels(rng, 80, 0.0);
  auto scene = octomap_scene(octree);
  const auto& robot = *robot_model();
  CollisionOptions options;
  options.moving_variables = robot.group("arm");
  options.padding = 0.01;
  options.self = false;
  CollisionChecker checker(scene, options);
  fcl::CollisionObjectd tree(std::make_shared<fcl::OcTreed>(octree));
  const auto moved = robot.links_moved_by(options.moving_variables);
  int near = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const JointVector q = random_arm(rng);
    const auto poses = forward_kinematics(robot, q);
    double reference = std::numeric_limits<double>::infinity();
    for (std::size_t l = 0; l < poses.size(); ++l) {
      if (!moved[l]) continue;
      for (const auto& shape : robot.links()[l].shapes) {
        fcl::CollisionObjectd part(make_geometry(shape, options.padding), poses[l] * shape.origin);
        fcl::DistanceRequestd request;
        fcl::DistanceResultd result;
        reference = std::min(reference, fcl::distance(&part, &tree, request, result));
      }
    }
    const double found = checker.world_clearance(q).distance;
    if (reference > 0.0) {
      EXPECT_NEAR(found, reference, 1e-6) << "trial " << trial;
    } else {
      EXPECT_LE(found, 0.0) << "trial " << trial;
    }
    near += reference > 0.0 && reference < 0.05 ? 1 : 0;
  }
  EXPECT_GT(near, 20);
}

TEST(Planning, AnEmptyOctomapIsNoObstacleAndNoCrash) {
  // FCL dereferences the missing root of an empty tree in distance queries (a SIGSEGV that
  // POST /v1/collision/check reached in the first second after start-up).
  auto scene = octomap_scene(std::make_shared<octomap::OcTree>(0.03));
  CollisionOptions options;
  options.moving_variables = robot_model()->group("arm");
  CollisionChecker checker(scene, options);
  EXPECT_TRUE(checker.valid(scene->current));
  EXPECT_TRUE(checker.contacts(scene->current).empty());
  EXPECT_GT(checker.clearance(scene->current).distance, 0.0);
  BaseCollisionOptions base_options;
  base_options.octomap = true;
  BaseCollisionChecker base(scene, base_options);
  EXPECT_TRUE(base.valid({0, 0, 0}));
}

TEST(Planning, IkSolvesRandomReachablePoses) {
  const auto& robot = *robot_model();
  std::mt19937 rng(11);
  int solved = 0;
  const int trials = 100;
  for (int trial = 0; trial < trials; ++trial) {
    const JointVector truth = random_arm(rng);
    IkRequest request;
    request.target = link_pose(robot, truth, robot.end_effector());
    request.seed = trial + 1;
    const auto result = solve_ik(robot, robot.group("arm"), robot.default_positions(), request);
    EXPECT_EQ(result.beyond_reach, 0.0) << "trial " << trial;  // the bound never refuses a pose
    if (result.solutions.empty()) continue;
    ++solved;
    const Isometry reached = link_pose(robot, result.solutions.front(), robot.end_effector());
    EXPECT_LT((reached.translation() - request.target.translation()).norm(), 1e-3);
    EXPECT_LT(rotation_error(reached.linear(), request.target.linear()).norm(), 0.01);
    for (int v : robot.group("arm")) {
      EXPECT_GE(result.solutions.front()[v], robot.variables()[v].limits.lower);
      EXPECT_LE(result.solutions.front()[v], robot.variables()[v].limits.upper);
    }
  }
  EXPECT_GE(solved, 97);
}

TEST(Planning, IkRefusesPosesBeyondTheArmsReachWithoutAnAttempt) {
  const auto& robot = *robot_model();
  IkRequest request;
  request.target = thesis_pose(1.5, 0.0, 0.5);  // 1.3 m from a 0.6 m arm
  request.max_attempts = 50;
  const auto result = solve_ik(robot, robot.group("arm"), robot.default_positions(), request);
  EXPECT_TRUE(result.solutions.empty());
  EXPECT_EQ(result.attempts, 0);
  EXPECT_GT(result.beyond_reach, 0.5);
  EXPECT_EQ(result.position_error, result.beyond_reach);
  EXPECT_NE(unreachable_reason(result).find("beyond the arm's reach"), std::string::npos);
}

TEST(Planning, TheReachBoundHoldsAtTheArmsFullStretch) {
  // Straight up (every joint at 0) is the Cyton's longest stretch: the bound is at most that far
  // from its shoulder, and a pose a centimetre farther out along the same line is refused.
  const auto& robot = *robot_model();
  const JointVector straight = robot.default_positions();
  IkRequest request;
  request.target = link_pose(robot, straight, robot.end_effector());
  request.max_attempts = 1;
  EXPECT_EQ(solve_ik(robot, robot.group("arm"), straight, request).beyond_reach, 0.0);
  const int shoulder = robot.variables()[robot.group("arm").front()].link;
  const Eigen::Vector3d origin = link_pose(robot, straight, shoulder).translation();
  const Eigen::Vector3d out = request.target.translation() - origin;
  request.target.translation() = origin + out * (1.0 + 0.15 / out.norm());
  const auto beyond = solve_ik(robot, robot.group("arm"), straight, request);
  EXPECT_GT(beyond.beyond_reach, 0.0);
  EXPECT_LT(beyond.beyond_reach, 0.15);
}

TEST(Planning, IkReportsUnreachablePosesWithinReachAfterItsAttempts) {
  const auto& robot = *robot_model();
  IkRequest request;
  // Within the reach bound, but at the first joint itself: the links cannot fold back onto it.
  const int shoulder = robot.variables()[robot.group("arm").front()].link;
  const Eigen::Vector3d origin =
      link_pose(robot, robot.default_positions(), shoulder).translation();
  request.target = thesis_pose(origin.x(), origin.y(), origin.z() + 0.01);
  request.max_attempts = 50;
  request.hard_timeout = 60.0 * test::slowdown();  // the budget decides, not the guard
  const auto result = solve_ik(robot, robot.group("arm"), robot.default_positions(), request);
  EXPECT_TRUE(result.solutions.empty());
  EXPECT_EQ(result.beyond_reach, 0.0);
  EXPECT_GT(result.position_error, 0.01);
  EXPECT_EQ(result.attempts, 50);
}

TEST(Planning, IkSecondChoiceGivesWhatASecondSolveWould) {
  // accept_otherwise is asked only of what accept refused, and its solutions are exactly those a
  // second solve with it as accept finds: a laxer check costs no second round of attempts.
  const auto& robot = *robot_model();
  IkRequest lax;
  lax.target = thesis_pose(0.45406, 0.18, 0.4447);
  lax.max_solutions = 3;
  lax.seed = 5;
  const auto elbow = robot.variable_index("elbow_pitch");
  lax.accept = [&](const JointVector& q) { return q[elbow] > 0.0; };
  const auto second = solve_ik(robot, robot.group("arm"), robot.default_positions(), lax);
  ASSERT_FALSE(second.solutions.empty());

  IkRequest strict = lax;
  strict.accept = [](const JointVector&) { return false; };
  strict.accept_otherwise = lax.accept;
  const auto both = solve_ik(robot, robot.group("arm"), robot.default_positions(), strict);
  EXPECT_TRUE(both.otherwise);
  EXPECT_GT(both.rejected, 0);
  EXPECT_EQ(both.solutions, second.solutions);
  EXPECT_FALSE(second.otherwise);
}

TEST(Planning, IkAnswersDependOnTheSeedNotOnTheLoad) {
  // The attempt budget decides, never the clock: the same seed gives the same solution even
  // while other threads keep both cores busy.
  const auto& robot = *robot_model();
  IkRequest request;
  request.target = thesis_pose(0.45406, 0.18, 0.4447);
  request.max_solutions = 3;
  request.seed = 7;
  const auto quiet = solve_ik(robot, robot.group("arm"), robot.default_positions(), request);
  std::atomic<bool> stop{false};
  std::vector<std::thread> load;
  for (int i = 0; i < 4; ++i) {
    load.emplace_back([&stop] {
      volatile double x = 0;
      while (!stop) x = x + std::sqrt(x + 1.0);
    });
  }
  const auto busy = solve_ik(robot, robot.group("arm"), robot.default_positions(), request);
  stop = true;
  for (auto& t : load) t.join();
  ASSERT_FALSE(quiet.solutions.empty());
  EXPECT_EQ(quiet.attempts, busy.attempts);
  EXPECT_EQ(quiet.solutions, busy.solutions);
}

namespace {

// The largest ratio, over samples and joints, of a forward difference of velocity (or of a
// velocity) to its limit: what a controller stepping through the samples sees.
double worst_ratio(const Trajectory& t, const TimingLimits& limits, bool accelerations) {
  double worst = 0.0;
  for (std::size_t k = 0; k < t.time.size(); ++k) {
    for (std::size_t j = 0; j < limits.velocity.size(); ++j) {
      if (!accelerations) {
        worst = std::max(worst, std::abs(t.velocities[k][j]) / limits.velocity[j]);
      } else if (k + 1 < t.time.size()) {
        const double dv = t.velocities[k + 1][j] - t.velocities[k][j];
        worst =
            std::max(worst, std::abs(dv) / (t.time[k + 1] - t.time[k]) / limits.acceleration[j]);
      }
    }
  }
  return worst;
}

}  // namespace

TEST(Planning, TimeParameterisationRespectsLimits) {
  const std::vector<std::vector<double>> path = {{0, 0}, {1.0, 0.5}, {1.2, -0.8}, {0.2, -0.2}};
  const TimingLimits limits{{2.0, 1.0}, {4.0, 3.0}};
  const auto trajectory = time_parameterize(path, limits);
  ASSERT_GT(trajectory.time.size(), 10u);
  EXPECT_EQ(trajectory.positions.front(), path.front());
  EXPECT_EQ(trajectory.positions.back(), path.back());
  EXPECT_LE(worst_ratio(trajectory, limits, false), 1.0 + 1e-6);
  EXPECT_LE(worst_ratio(trajectory, limits, true), 1.0 + 1e-6);
  for (std::size_t k = 0; k < trajectory.time.size(); ++k) {
    for (std::size_t j = 0; j < 2; ++j) {
      EXPECT_LE(std::abs(trajectory.accelerations[k][j]), limits.acceleration[j] * (1 + 1e-6));
    }
  }
  EXPECT_EQ(trajectory.velocities.back(), (std::vector<double>{0.0, 0.0}));
  // Not needlessly slow: joint 1 alone needs >= 2.1 rad at 1 rad/s.
  EXPECT_LT(trajectory.duration(), 2 * (2.1 / 1.0 + 1.0));
  std::vector<double> q, qd, qdd;
  trajectory.sample(trajectory.duration() / 2, q, qd, qdd);
  EXPECT_EQ(q.size(), 2u);
}

TEST(Planning, TimeParameterisationKeepsTheLimitsOnRandomPathsWithCorners) {
  // Forward differences of the sampled velocities: a velocity jump at a corner on top of the
  // acceleration budget once reached 1.5x the limit (central differences hid it).
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> joint(-2.0, 2.0);
  const TimingLimits limits{{1.0, 1.0, 3.74, 1.0, 1.0, 1.0, 1.0},
                            {3.0, 2.0, 4.0, 3.0, 5.0, 5.0, 5.0}};
  double worst_velocity = 0.0, worst_acceleration = 0.0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<std::vector<double>> path;
    const int points = 2 + trial % 5;
    for (int k = 0; k < points; ++k) {
      std::vector<double> q(7);
      for (double& x : q) x = joint(rng);
      path.push_back(q);
    }
    const auto t = time_parameterize(path, limits);
    worst_velocity = std::max(worst_velocity, worst_ratio(t, limits, false));
    worst_acceleration = std::max(worst_acceleration, worst_ratio(t, limits, true));
  }
  EXPECT_LE(worst_velocity, 1.0 + 1e-6);
  EXPECT_LE(worst_acceleration, 1.0 + 1e-6);
}

TEST(Planning, AStraightMoveUsesTheWholeAccelerationLimit) {
  // 1 rad at 4 rad/s^2 with no velocity limit in the way: bang-bang takes 2 sqrt(1/4) = 1.0 s
  // (the old timing spent half its budget on turns that are not there: 1.41 s).
  const TimingLimits limits{{100.0}, {4.0}};
  const auto t = time_parameterize({{0.0}, {1.0}}, limits);
  EXPECT_LT(t.duration(), 1.05);
  EXPECT_GE(t.duration(), 0.999);
  EXPECT_LE(worst_ratio(t, limits, true), 1.0 + 1e-6);
}

TEST(Planning, EveryPlannerSolvesAnEasyProblem) {
  const auto& robot = *robot_model();
  JointVector start = robot.default_positions();
  const auto scene = table_scene(start);
  for (const auto& name : geometric_planner_names()) {
    ArmPlanRequest request;
    request.planner = name;
    // The optimising planners use all of it; the others need a fraction (FMT samples 1000 states
    // first, which on a loaded machine or under a sanitizer takes its time).
    const bool samples_first = name == "FMT" || name == "BFMT";
    request.timeout = (samples_first ? 3.0 : 1.0) * test::slowdown();
    request.seed = 1;
    request.goal = JointGoal{{0.6, -0.3, 0.4, 0.5, -0.2, 0.3, 0.1}};
    const auto result = plan_arm(scene, request);
    EXPECT_TRUE(result.success) << name << ": " << result.error;
    if (!result.success) continue;
    EXPECT_NEAR(result.path.back()[0], 0.6, 1e-9) << name;
    EXPECT_GT(result.trajectory.duration(), 0.0) << name;
  }
}

TEST(Planning, AroundTheCanWithTheOrientationConstraint) {
  const auto& robot = *robot_model();
  const auto scene0 = table_scene();
  IkRequest ik;
  ik.target = thesis_pose(0.45406, -0.18, 0.4447);
  const auto start = solve_ik(robot, robot.group("arm"), scene0->current, ik);
  ASSERT_FALSE(start.solutions.empty());
  const auto scene = table_scene(start.solutions.front());
  for (const bool constrained : {false, true}) {
    ArmPlanRequest request;
    request.seed = 3;
    request.goal = PoseGoal{thesis_pose(0.45406, 0.18, 0.4447)};
    if (constrained) {
      OrientationConstraint constraint;
      constraint.orientation = Eigen::Quaterniond(thesis_pose(0, 0, 0).linear());
      request.path_constraint = constraint;
    }
    const auto result = plan_arm(scene, request);
    ASSERT_TRUE(result.success) << (constrained ? "constrained: " : "free: ") << result.error;
    const Isometry end = link_pose(
        robot,
        [&] {
          JointVector q = scene->current;
          for (std::size_t k = 0; k < result.variables.size(); ++k)
            q[result.variables[k]] = result.path.back()[k];
          return q;
        }(),
        robot.end_effector());
    EXPECT_LT((end.translation() - Eigen::Vector3d(0.45406, 0.18, 0.4447)).norm(), 1e-3);
    if (constrained) {
      EXPECT_LE(result.max_orientation_deviation, 0.1 + 1e-6);
    }
    EXPECT_LT(result.ee_path_length, 1.0);
  }
}

TEST(Planning, TheTravelBoundHoldsForEveryPointOfTheArm) {
  // Every shape's corners (and the link frames) move no farther than the bound says.
  const auto& robot = *robot_model();
  const auto arm = robot.group("arm");
  const TravelBound bound(robot, arm);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(-0.2, 0.2);
  const auto points = [&](const JointVector& q) {
    std::vector<Eigen::Vector3d> out;
    const auto poses = forward_kinematics(robot, q);
    for (std::size_t l = 0; l < poses.size(); ++l) {
      out.push_back(poses[l].translation());
      for (const auto& shape : robot.links()[l].shapes) {
        for (int corner = 0; corner < 8; ++corner) {
          const Eigen::Vector3d sign(corner & 1 ? 1 : -1, corner & 2 ? 1 : -1, corner & 4 ? 1 : -1);
          out.push_back(poses[l] * shape.origin * Eigen::Vector3d(shape.size.cwiseProduct(sign)));
        }
      }
    }
    return out;
  };
  double tightest = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const JointVector a = random_arm(rng);
    JointVector b = a;
    std::vector<double> qa, qb;
    for (int v : arm) {
      b[v] += step(rng);
      qa.push_back(a[v]);
      qb.push_back(b[v]);
    }
    const double limit = bound.travel(qa, qb);
    const auto pa = points(a);
    const auto pb = points(b);
    for (std::size_t k = 0; k < pa.size(); ++k) {
      const double moved = (pb[k] - pa[k]).norm();
      ASSERT_LE(moved, limit + 1e-9) << "trial " << trial << " point " << k;
      tightest = std::max(tightest, moved / limit);
    }
  }
  EXPECT_GT(tightest, 0.3);  // a bound, but not a useless one
}

TEST(Planning, SweptChecksAdvanceAlongAWorldThatKeepsJustThePadding) {
  // The arm swings about shoulder_base over a floor slab: every point keeps its height, so the
  // clearance stays what it was at the start, just over the padding. Checks padded by half a
  // spacing fail there; conservative advancement proves the motion clear.
  const auto& robot = *robot_model();
  const auto arm = robot.group("arm");
  IkRequest ik;
  ik.target = thesis_pose(0.45406, -0.18, 0.4447);
  const auto start = solve_ik(robot, arm, robot.default_positions(), ik);
  ASSERT_FALSE(start.solutions.empty());
  const JointVector q0 = start.solutions.front();
  const auto slab_scene = [&](double top) {
    auto scene = std::make_shared<PlanningScene>();
    scene->robot = robot_model();
    scene->acm = acm();
    scene->current = q0;
    scene->objects.push_back(box_object("slab", {0.0, 0.0, top - 0.05}, {1.5, 1.5, 0.05}));
    return PlanningScenePtr(scene);
  };
  CollisionOptions options;
  options.moving_variables = arm;
  options.self = false;
  const double padding = 0.01;
  // Raise the slab until the arm's lowest point is padding + 1 mm above it.
  double top = 0.0;
  {
    CollisionChecker distance(slab_scene(top), options);
    top = distance.clearance(q0).distance - (padding + 0.001);
  }
  std::vector<double> a, b;
  for (int v : arm) a.push_back(q0[v]);
  b = a;
  b[0] += 0.08;  // shoulder_base
  options.padding = padding;
  options.self = true;
  {
    SweptPathChecker swept(slab_scene(top), options, arm, q0, {a, b}, 0.004);
    EXPECT_GE(swept.endpoint_margins()[0], 0.0005);  // a lower bound: 1 mm, or the next level
    EXPECT_LE(swept.endpoint_margins()[0], 0.001 + 1e-6);
    EXPECT_TRUE(swept.clear_path({a, b}));
  }
  {  // 2 mm higher, the same motion keeps 1 mm less than the padding: refused.
    SweptPathChecker swept(slab_scene(top + 0.002), options, arm, q0, {}, 0.004);
    EXPECT_FALSE(swept.clear_motion(a, b));
  }
}

TEST(Planning, SweptLeapsKeepThePaddingEverywhereTheyClear) {
  // Random voxels around the arm, self-collision on: every motion the swept check clears (mostly
  // by free_travel's leaps) keeps its promise at dense samples, checked by FCL alone: the robot's
  // own shapes at least the padding from the world, and no self-collision.
  std::mt19937 rng(11);
  const auto& robot = *robot_model();
  auto scene = octomap_scene(random_voxels(rng, 60, 0.2));
  scene->objects.push_back(box_object("shelf", {0.45, 0.0, 0.35}, {0.15, 0.3, 0.01}));
  const auto arm = robot.group("arm");
  CollisionOptions options;
  options.moving_variables = arm;
  options.padding = 0.01;
  CollisionChecker exact(scene, options);
  CollisionOptions bare = options;
  bare.padding = 0.0;
  bare.box_proofs = false;  // FCL alone
  CollisionChecker fcl_alone(scene, bare);
  const TravelBound bound(robot, arm);
  std::uniform_real_distribution<double> step(-0.4, 0.4);
  int cleared = 0;
  double spacings = 0.0;  // the checks the swept check would make without leaps
  std::size_t checks = 0;
  for (int trial = 0; trial < 300 && cleared < 60; ++trial) {
    const JointVector q = random_arm(rng);
    if (!exact.valid(q)) continue;
    std::vector<double> a, b;
    for (int v : arm) {
      a.push_back(q[v]);
      b.push_back(q[v] + step(rng));
    }
    SweptPathChecker swept(scene, options, arm, scene->current, {a}, 0.004);
    if (!swept.clear_motion(a, b)) continue;
    ++cleared;
    const double travel = bound.travel(a, b);
    spacings += travel / 0.004;
    checks += swept.checks();
    const int samples = static_cast<int>(std::ceil(travel / 0.0005));
    for (int k = 0; k <= samples; ++k) {
      JointVector p = scene->current;
      for (std::size_t j = 0; j < arm.size(); ++j) p[arm[j]] = a[j] + (b[j] - a[j]) * k / samples;
      ASSERT_TRUE(fcl_alone.valid(p)) << "trial " << trial << " sample " << k;
      ASSERT_GE(fcl_alone.world_clearance(p).distance, options.padding - 1e-6)
          << "trial " << trial << " sample " << k << " of " << samples;
    }
  }
  EXPECT_GE(cleared, 30);
  // The leaps do the work: far fewer evaluations than one per spacing.
  EXPECT_LT(static_cast<double>(checks), 0.5 * spacings);
}

TEST(Planning, PlannedPathsKeepThePaddingAtEveryPoint) {
  // A 1 cm plate over the can: paths from one side of the can to the other pass close to it.
  const auto& robot = *robot_model();
  auto base_scene = std::make_shared<PlanningScene>(*table_scene());
  base_scene->objects.push_back(box_object("plate", {0.48, 0.0, 0.62}, {0.12, 0.12, 0.005}));
  IkRequest ik;
  ik.target = thesis_pose(0.45406, -0.18, 0.4447);
  const auto start = solve_ik(robot, robot.group("arm"), base_scene->current, ik);
  ASSERT_FALSE(start.solutions.empty());
  base_scene->current = start.solutions.front();
  const PlanningScenePtr scene = base_scene;
  CollisionOptions exact;
  exact.self = false;
  exact.moving_variables = robot.group("arm");
  CollisionChecker distance(scene, exact);
  int succeeded = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    ArmPlanRequest request;
    request.seed = seed;
    request.timeout = 2.0 * test::slowdown();
    request.collision.padding = 0.01;
    request.goal = PoseGoal{thesis_pose(0.45406, 0.18, 0.4447)};
    const auto result = plan_arm(scene, request);
    if (!result.success) continue;
    ++succeeded;
    EXPECT_GE(result.min_clearance, 0.01 - 1e-6) << "seed " << seed;
    // Dense re-check, independent of the bound: joint steps of at most 1 mrad (under 1 mm).
    const auto& vars = result.variables;
    double closest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < result.path.size(); ++i) {
      const auto& a = result.path[i - 1];
      const auto& b = result.path[i];
      double span = 0.0;
      for (std::size_t j = 0; j < a.size(); ++j) span = std::max(span, std::abs(b[j] - a[j]));
      const int pieces = std::max(1, static_cast<int>(std::ceil(span / 0.001)));
      for (int k = 0; k <= pieces; ++k) {
        JointVector q = scene->current;
        for (std::size_t j = 0; j < vars.size(); ++j) {
          q[vars[j]] = a[j] + (b[j] - a[j]) * k / pieces;
        }
        closest = std::min(closest, distance.clearance(q).distance);
      }
    }
    EXPECT_GE(closest, 0.01 - 1e-4) << "seed " << seed;
  }
  EXPECT_GE(succeeded, 8);
}

TEST(Planning, BadRequestsFailBeforePlanning) {
  const auto& robot = *robot_model();
  const auto scene = table_scene();
  const auto code = [&](ArmPlanRequest request) {
    try {
      prepare_arm_plan(scene, request);
    } catch (const PlanRequestError& error) {
      return std::string(porthos::to_string(error.code()));
    }
    return std::string("accepted");
  };
  ArmPlanRequest ok;
  ok.goal = JointGoal{{0.2, 0, 0, 0, 0, 0, 0}};
  ok.timeout = 5.0 * test::slowdown();  // also the goal IK's guard
  EXPECT_EQ(code(ok), "accepted");
  auto bad = ok;
  bad.planner = "Dijkstra";
  EXPECT_EQ(code(bad), "unknown_planner");
  bad = ok;
  bad.params = {{"range", "fast"}};
  EXPECT_EQ(code(bad), "invalid_parameter");
  bad = ok;
  bad.timeout = 0;
  EXPECT_EQ(code(bad), "out_of_range");
  bad = ok;
  bad.goal = JointGoal{{0, 2.0, 0, 0, 0, 0, 0}};
  EXPECT_EQ(code(bad), "out_of_range");
  bad = ok;
  bad.goal = JointGoal{{0, 1.2, 0, 1.2, 0, 0, 0}};  // into the table
  EXPECT_EQ(code(bad), "goal_in_collision");
  bad = ok;
  bad.goal = PoseGoal{thesis_pose(2.0, 0, 0.5)};
  const auto started = std::chrono::steady_clock::now();
  EXPECT_EQ(code(bad), "goal_unreachable");
  // Refused by IK's attempt budget, long before planning would end; under a sanitizer IK runs
  // some 20x slower and the plan's timeout (IK's guard) bounds it.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(),
            test::slowdown() > 1.0 ? ok.timeout + 1.0 : 1.0);
  bad = ok;
  bad.goal = PoseGoal{thesis_pose(0.48, 0.0, 0.44)};  // inside the can
  EXPECT_EQ(code(bad), "goal_in_collision");
  JointVector into_table = scene->current;
  into_table[robot.variable_index("shoulder_pitch")] = 1.2;
  into_table[robot.variable_index("elbow_pitch")] = 1.2;
  EXPECT_THROW(prepare_arm_plan(table_scene(into_table), ok), PlanRequestError);
}

// 100,000 nested elements overflow urdfdom's recursion: the size check refuses them first, also
// when a quoted attribute value looks like the end of an empty element.
TEST(Planning, DeeplyNestedUrdfIsRefusedBeforeParsing) {
  for (const std::string element :
       {"<a>", "<a x=\"/>\">", "<a x='/>'>", "<a x=\"'\" y='/>'>", "<a x=\"</b>\">",
        "<a x = \"</b>\">", "<!-- </a> --><a>", "<![CDATA[</a>]]><a>", "<a x=b\"c>"}) {
    std::string urdf = "</x></x></x><robot name=\"r\">";  // stray end tags first: no credit
    for (int i = 0; i < 100000; ++i) urdf += element;
    try {
      robot_model_from_urdf(urdf, {{"arm", {"j1"}}}, "l1");
      ADD_FAILURE() << element << ": accepted";
    } catch (const std::runtime_error& error) {
      EXPECT_NE(std::string(error.what()).find("nests elements too deeply"), std::string::npos)
          << element << ": " << error.what();
    }
  }
  // Empty elements, quoted or not, do not nest.
  std::string flat = "<robot name=\"r\">";
  for (int i = 0; i < 1000; ++i) flat += "<a x=\">\"/>";
  flat += "<link name=\"l1\"/></robot>";
  try {
    robot_model_from_urdf(flat, {}, "l1");
  } catch (const std::runtime_error& error) {
    EXPECT_EQ(std::string(error.what()).find("nests elements too deeply"), std::string::npos)
        << error.what();
  }
}

TEST(Planning, ExportedUrdfReloadsWithTheSameKinematics) {
  const auto& robot = *robot_model();
  const std::string urdf = to_urdf(robot);
  std::map<std::string, std::vector<std::string>> groups;
  for (const auto& [name, vars] : robot.groups()) {
    for (int v : vars) groups[name].push_back(robot.variables()[v].name);
  }
  const RobotModel reloaded = robot_model_from_urdf(urdf, groups, "link7");
  ASSERT_EQ(reloaded.links().size(), robot.links().size());
  ASSERT_EQ(reloaded.variables().size(), robot.variables().size());
  std::mt19937 rng(9);
  for (int trial = 0; trial < 100; ++trial) {
    const JointVector q = random_arm(rng);
    // Variables may come in another order: map by name.
    JointVector r(q.size());
    for (std::size_t v = 0; v < q.size(); ++v)
      r[reloaded.variable_index(robot.variables()[v].name)] = q[v];
    for (std::size_t l = 0; l < robot.links().size(); ++l) {
      const int m = reloaded.link_index(robot.links()[l].name);
      ASSERT_GE(m, 0);
      const Isometry a = link_pose(robot, q, static_cast<int>(l));
      const Isometry b = link_pose(reloaded, r, m);
      ASSERT_LT((a.translation() - b.translation()).norm(), 1e-6) << robot.links()[l].name;
      ASSERT_LT((a.linear() - b.linear()).norm(), 1e-6) << robot.links()[l].name;
    }
  }
  // Limits and shapes survive too.
  const auto& pitch = reloaded.variables()[reloaded.variable_index("shoulder_pitch")].limits;
  EXPECT_DOUBLE_EQ(pitch.upper, 1.4835);
  EXPECT_DOUBLE_EQ(pitch.velocity, 6.16);
  EXPECT_EQ(reloaded.links()[reloaded.link_index("link1")].shapes.size(), 3u);
}

// ---- Cartesian paths

namespace {

// link7 above table_can's table, fingers pointing along +x and closing along y (the lab's grasp
// orientation, ROBOT.md section 8), `height` above the table top.
Isometry above_the_table(double height) {
  Isometry pose = translation(0.41, -0.19, 0.38 + height);
  pose.linear() = Eigen::Quaterniond(0.0, 0.7071068, 0.7071068, 0.0).toRotationMatrix();
  return pose;
}

JointVector arm_at(const Isometry& link7) {
  const auto& robot = *robot_model();
  IkRequest request;
  request.target = link7;
  const auto solved = solve_ik(robot, robot.group("arm"), robot.default_positions(), request);
  EXPECT_FALSE(solved.solutions.empty());
  return solved.solutions.empty() ? robot.default_positions() : solved.solutions.front();
}

ArmPlanRequest cartesian_request(std::vector<Isometry> waypoints, double min_fraction = 1.0) {
  ArmPlanRequest request;
  CartesianGoal goal;
  goal.waypoints = std::move(waypoints);
  goal.min_fraction = min_fraction;
  request.goal = goal;
  request.collision.octomap = false;
  return request;
}

}  // namespace

TEST(CartesianPath, TheGripperFollowsTheLines) {
  const auto scene = table_scene(arm_at(above_the_table(0.15)));
  Isometry lower = above_the_table(0.08);
  Isometry aside = above_the_table(0.08);
  aside.translation().x() -= 0.08;
  const auto result = plan_arm(scene, cartesian_request({lower, aside}));
  ASSERT_TRUE(result.success) << result.error;
  EXPECT_EQ(result.planner, "cartesian");
  EXPECT_DOUBLE_EQ(result.fraction, 1.0);
  EXPECT_TRUE(result.valid);
  EXPECT_LT(result.max_line_deviation, 0.001);
  EXPECT_NEAR(result.ee_path_length, 0.15, 0.003);
  // Each step's IK lands within its tolerance: the path ends at the last waypoint.
  const auto& robot = *scene->robot;
  const JointVector end = [&] {
    JointVector q = scene->current;
    for (std::size_t k = 0; k < result.variables.size(); ++k) {
      q[result.variables[k]] = result.trajectory.positions.back()[k];
    }
    return q;
  }();
  const Isometry reached = link_pose(robot, end, robot.end_effector());
  EXPECT_LT((reached.translation() - aside.translation()).norm(), 5e-4);
  EXPECT_LT(Eigen::AngleAxisd(reached.linear().transpose() * aside.linear()).angle(), 5e-3);
}

TEST(CartesianPath, ALineIntoTheTableStopsWhereItWouldCollide) {
  const auto scene = table_scene(arm_at(above_the_table(0.15)));
  const auto into = above_the_table(-0.05);
  const auto refused = plan_arm(scene, cartesian_request({into}));
  EXPECT_FALSE(refused.success);
  EXPECT_LT(refused.fraction, 0.9);
  EXPECT_GT(refused.fraction, 0.3);
  EXPECT_NE(refused.error.find("collision at"), std::string::npos) << refused.error;
  EXPECT_NE(refused.error.find("table"), std::string::npos) << refused.error;

  const auto partial = plan_arm(scene, cartesian_request({into}, 0.3));
  ASSERT_TRUE(partial.success) << partial.error;
  EXPECT_DOUBLE_EQ(partial.fraction, refused.fraction);
  EXPECT_NE(partial.error.find("stopped early"), std::string::npos);
  EXPECT_GT(partial.min_clearance, 0.0);
}

TEST(CartesianPath, AnEndABareHairFromTheTableCannotBeProvedAndSaysSo) {
  // Lowering onto the table: the height where the line's end comes within a tenth of a
  // millimetre of it (bisected on the planned lines). The end keeps the padding (0), but the
  // swept check proves a motion into an end only where it keeps swept_spacing / 32 more; a
  // millimetre higher the same line is proved.
  const auto scene = table_scene(arm_at(above_the_table(0.15)));
  CollisionOptions world;
  world.octomap = false;
  world.self = false;
  world.moving_variables = scene->robot->group("arm");
  CollisionChecker distance(scene, world);
  const auto end_clearance = [&](double height) {
    const auto line = plan_arm(scene, cartesian_request({above_the_table(height)}));
    if (line.fraction < 1.0) return -1.0;
    JointVector q = scene->current;
    for (std::size_t k = 0; k < line.variables.size(); ++k)
      q[line.variables[k]] = line.path.back()[k];
    return distance.clearance(q).distance;
  };
  double touching = -0.05;
  double clear = 0.08;
  ASSERT_LT(end_clearance(touching), 0.0);
  double gap = end_clearance(clear);
  ASSERT_GT(gap, 0.0);
  for (int i = 0; i < 40 && gap > 1e-4; ++i) {
    const double middle = (touching + clear) / 2;
    const double at_middle = end_clearance(middle);
    if (at_middle > 0.0) {
      clear = middle;
      gap = at_middle;
    } else {
      touching = middle;
    }
  }
  ASSERT_LT(gap, 1e-4);
  const auto unproved = plan_arm(scene, cartesian_request({above_the_table(clear)}));
  EXPECT_FALSE(unproved.success);
  EXPECT_DOUBLE_EQ(unproved.fraction, 1.0);
  EXPECT_NE(unproved.error.find("its end keeps less than 0.125 mm beyond the padding"),
            std::string::npos)
      << unproved.error;
  const auto proved = plan_arm(scene, cartesian_request({above_the_table(clear + 0.001)}));
  EXPECT_TRUE(proved.success) << proved.error;
}

TEST(CartesianPath, RequestsOutsideTheLimitsAreRefusedBeforePlanning) {
  const auto scene = table_scene(arm_at(above_the_table(0.15)));
  auto request = cartesian_request({above_the_table(0.1)});
  std::get<CartesianGoal>(request.goal).step = 0.0;
  EXPECT_THROW(prepare_arm_plan(scene, request), PlanRequestError);
  auto far = cartesian_request({above_the_table(0.1)});
  std::get<CartesianGoal>(far.goal).waypoints.front().translation().x() += 500.0;  // 500 m
  EXPECT_THROW(prepare_arm_plan(scene, far), PlanRequestError);
  EXPECT_THROW(prepare_arm_plan(scene, cartesian_request({})), PlanRequestError);
}
