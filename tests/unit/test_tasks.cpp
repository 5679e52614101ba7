// The checks a pick or place task makes before anything moves, on the real model: base placement
// (planning/base_placement.hpp) and the arm's stages from a placed base (server/tasks/).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "porthos/planning/base_collision.hpp"
#include "porthos/planning/base_placement.hpp"
#include "porthos/planning/ik.hpp"
#include "porthos/planning/kinematics.hpp"
#include "tasks/task_stages.hpp"
#include "test_support.hpp"
#include "world/planning_scene_builder.hpp"

using namespace porthos;

namespace {

struct TwoTables {
  model::ScenePtr model = test::scene("two_tables");
  sim::Simulation simulation{model};
  planning::PlanningScenePtr scene =
      world::build_planning_scene(test::snapshot(simulation), nullptr);
  const planning::WorldObject& can = *scene->find_object("can");
  Eigen::Vector2d can_xy = can.pose.translation().head<2>();
};

double shoulder_distance(const planning::PlanningScene& scene, const Eigen::Vector2d& target) {
  const auto& robot = *scene.robot;
  const Eigen::Vector3d shoulder =
      scene.base_pose *
      planning::link_pose(robot, scene.current, robot.link_index("link1")).translation();
  return (shoulder.head<2>() - target).norm();
}

}  // namespace

TEST(BasePlacement, TheNearestCollisionFreePoseWithTheTargetInReach) {
  TwoTables world;
  int asked = 0;
  planning::BasePlacementOptions exact;
  exact.stop_error = 0.0;
  const auto placement = planning::place_base(
      world.scene, world.can_xy, [&](const planning::PlanningScenePtr&) { return ++asked == 3; },
      exact);
  ASSERT_TRUE(placement);
  EXPECT_EQ(placement->tried, 3);  // the first two candidates refused by `works`
  EXPECT_EQ(asked, 3);
  const auto there = planning::with_base_at(*world.scene, placement->pose);
  planning::BaseCollisionOptions padded;
  padded.padding = 0.05;
  planning::BaseCollisionChecker checker(world.scene, padded);
  EXPECT_TRUE(checker.valid(placement->pose));
  const double reach = shoulder_distance(*there, world.can_xy);
  EXPECT_GE(reach, 0.22 - 1e-9);
  EXPECT_LE(reach, 0.38 + 1e-9);
  // The can is 1.8 m ahead and table_a's edge 1.625 m: the base stops short of the edge.
  EXPECT_GT(placement->travel, 1.0);
  EXPECT_LT(placement->travel, 1.6);
  EXPECT_LT(placement->pose.x + 0.25, 1.625);
}

TEST(BasePlacement, ACandidateMustAlsoWorkWhereTheBaseMayStopAroundIt) {
  TwoTables world;
  std::vector<planning::Pose2D> asked;
  const auto placement =
      planning::place_base(world.scene, world.can_xy, [&](const planning::PlanningScenePtr& at) {
        asked.push_back(planning::base_pose_2d(*at));
        return true;
      });
  ASSERT_TRUE(placement);
  ASSERT_EQ(asked.size(), 5u);  // ahead, behind, left, right of it, then the candidate itself
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(std::hypot(asked[i].x - placement->pose.x, asked[i].y - placement->pose.y), 0.02,
                1e-6);
  }
  EXPECT_NEAR(asked[4].x, placement->pose.x, 1e-9);
  EXPECT_NEAR(asked[4].y, placement->pose.y, 1e-9);
}

TEST(BasePlacement, NothingWorksSaysHowHardItLooked) {
  TwoTables world;
  planning::BasePlacementOptions options;
  options.max_tried = 7;
  planning::BasePlacement searched;
  const auto placement = planning::place_base(
      world.scene, world.can_xy, [](const planning::PlanningScenePtr&) { return false; }, options,
      &searched);
  EXPECT_FALSE(placement);
  EXPECT_EQ(searched.tried, 7);
  EXPECT_EQ(searched.candidates, 32 * 5 * 6);
}

TEST(TaskStages, TheTwoTablesCanIsPickedAfterDrivingToAPlacedBase) {
  TwoTables world;
  const auto gripper = tasks::gripper_geometry(*world.model);
  const tasks::TaskSettings settings;
  tasks::StageSearch here;
  EXPECT_FALSE(tasks::pick_stages(world.scene, world.can, gripper, std::nullopt, settings, here));
  EXPECT_GT(here.tried, 0);
  EXPECT_EQ(here.tried, here.out_of_reach + here.in_collision);

  const auto carry = tasks::carry_posture(world.scene, nullptr);
  ASSERT_TRUE(carry);
  const auto carrying = tasks::with_arm_at(*world.scene, *carry);
  std::optional<std::vector<tasks::Stage>> stages;
  const auto placement =
      planning::place_base(carrying, world.can_xy, [&](const planning::PlanningScenePtr& there) {
        tasks::StageSearch search;
        stages = tasks::pick_stages(there, world.can, gripper, std::nullopt, settings, search);
        return stages.has_value();
      });
  ASSERT_TRUE(placement);
  ASSERT_TRUE(stages);
  std::vector<std::string> names;
  for (const auto& stage : *stages) names.push_back(stage.name);
  EXPECT_EQ(names, (std::vector<std::string>{"open", "pre-grasp", "approach", "close", "lift"}));
  EXPECT_LT(placement->tried, 20);
}

namespace {

// table_pick's can in the hand, lifted 5 cm as the pick leaves it: the scene holding it.
struct CanInHand {
  sim::Simulation simulation{test::scene("table_pick")};
  planning::PlanningScenePtr scene =
      world::build_planning_scene(test::snapshot(simulation), nullptr);
  planning::AttachedObject held;
  planning::PlanningScenePtr held_scene;

  CanInHand() {
    const auto& robot = *scene->robot;
    const auto& can = *scene->find_object("can");
    tasks::StageSearch search;
    const auto stages = tasks::pick_stages(scene, can, tasks::gripper_geometry(simulation.scene()),
                                           std::nullopt, tasks::TaskSettings{}, search);
    if (!stages) return;
    planning::IkRequest ik;
    ik.target = (*stages)[2].line.waypoints.front();  // the approach's end: link7 at the grasp
    ik.target.translation().z() += 0.05;
    const auto grasp = planning::solve_ik(robot, robot.group("arm"), scene->current, ik);
    if (grasp.solutions.empty()) return;
    auto holding = std::make_shared<planning::PlanningScene>(*scene);
    holding->current = grasp.solutions.front();
    const int link7 = robot.link_index("link7");
    held = {"can",
            link7,
            {},
            can.shapes,
            {link7, robot.link_index("claw1"), robot.link_index("claw2")}};
    held.link_to_object =
        (*stages)[2].line.waypoints.front().inverse() * scene->base_pose.inverse() * can.pose;
    holding->attached.push_back(held);
    std::erase_if(holding->objects, [](const auto& o) { return o.name == "can"; });
    held_scene = holding;
  }
};

}  // namespace

TEST(TaskStages, HoldingTheCanTheArmCarriesItUprightPulledInOverTheBase) {
  CanInHand hand;
  ASSERT_TRUE(hand.held_scene);
  const auto& robot = *hand.scene->robot;
  const int link7 = robot.link_index("link7");
  const auto& held = hand.held;
  const auto& held_scene = hand.held_scene;

  const auto carry = tasks::carry_posture(held_scene, &held);
  ASSERT_TRUE(carry);
  const auto carrying = tasks::with_arm_at(*held_scene, *carry);
  const planning::Isometry object =
      planning::link_pose(robot, carrying->current, link7) * held.link_to_object;
  EXPECT_LT(std::acos(std::clamp(object.linear()(2, 2), -1.0, 1.0)), 0.02);  // upright
  const Eigen::Vector3d shoulder =
      planning::link_pose(robot, carrying->current, robot.link_index("link1")).translation();
  EXPECT_LE((object.translation() - shoulder).head<2>().norm(), 0.34 + 1e-3);
  // Closer in than where it was picked (0.36 m from the shoulder).
  const planning::Isometry picked_at =
      planning::link_pose(robot, held_scene->current, link7) * held.link_to_object;
  EXPECT_LT((object.translation() - shoulder).head<2>().norm(),
            (picked_at.translation() - shoulder).head<2>().norm());
}

TEST(TaskStages, ThePlacesLoweringStillPlansFromWhereTheTransportStoppedAFewMillimetresOff) {
  // two_tables' place (the can at 0.10, 2.28 on table_b) from base poses around the one a CI run
  // drove to. The lower stage plans its line again from where the transport stopped: the arm's
  // joints a little off the posture checked (a gripper up to 7 mm off there). From each such
  // start the line must still pass the exact swept check, and the arm's links keep clear of the
  // table: in that run the elbow ended a tenth of a millimetre above table_b's edge, too little
  // for the swept check to prove, and the place failed.
  CanInHand hand;
  ASSERT_TRUE(hand.held_scene);
  TwoTables world;
  const auto& robot = *world.scene->robot;
  const auto& arm = robot.group("arm");
  int placed = 0;
  for (const double dx : {-0.015, 0.0, 0.015}) {
    for (const double dy : {-0.015, 0.0, 0.015}) {
      auto there = std::make_shared<planning::PlanningScene>(
          *planning::with_base_at(*world.scene, {0.067 + dx, 1.769 + dy, 1.767}));
      std::erase_if(there->objects, [](const auto& o) { return o.name == "can"; });
      there->attached = {hand.held};
      there->current = hand.held_scene->current;  // as it was lifted
      const auto carry = tasks::carry_posture(there, &hand.held);
      ASSERT_TRUE(carry);
      const auto carrying = tasks::with_arm_at(*there, *carry);
      tasks::StageSearch search;
      const auto stages = tasks::place_stages(carrying, hand.held, {0.10, 2.28, 0.44},
                                              tasks::TaskSettings{}, search);
      if (!stages) continue;  // the base placement would try another pose
      ++placed;
      const auto& lower = (*stages)[1];
      ASSERT_EQ(lower.name, "lower");
      const auto above = tasks::with_arm_at(*carrying, (*stages)[0].joints);
      planning::ArmPlanRequest request;
      request.collision.octomap = false;
      request.collision.padding = lower.padding;
      request.goal = lower.line;
      auto bare = std::make_shared<planning::PlanningScene>(*above);
      bare->attached.clear();
      planning::CollisionOptions arm_only;
      arm_only.octomap = false;
      arm_only.self = false;
      arm_only.moving_variables = arm;
      planning::CollisionChecker links(bare, arm_only);
      for (int off = 0; off < 2 * static_cast<int>(arm.size()) + 1; ++off) {
        auto start = std::make_shared<planning::PlanningScene>(*above);
        if (off > 0) start->current[arm[(off - 1) / 2]] += off % 2 == 1 ? 0.01 : -0.01;  // rad
        const auto line = planning::plan_arm(start, request);
        ASSERT_TRUE(line.success) << dx << " " << dy << " joint offset " << off << ": "
                                  << line.error;
        for (const auto& values : line.path) {
          const auto at = tasks::with_arm_at(*start, values);
          EXPECT_GT(links.clearance(at->current).distance, 0.005)
              << dx << " " << dy << " offset " << off;
        }
      }
    }
  }
  EXPECT_GE(placed, 5);
}
