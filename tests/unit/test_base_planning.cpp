// Base planning on the real model and scenes: the footprint checker, every control planner and
// the geometric (Dubins, Reeds-Shepp) modes on the thesis's cylinder problem, bad requests, and
// the timing of base paths.

#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <cmath>
#include <numbers>
#include <random>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include "porthos/planning/base_planner.hpp"
#include "porthos/planning/dubins_space.hpp"
#include "test_support.hpp"
#include "world/planning_scene_builder.hpp"

using namespace porthos;
using namespace porthos::planning;

namespace {

PlanningScenePtr planning_scene(const std::string& name,
                                const std::map<std::string, double>& joints = {}) {
  sim::Simulation simulation(test::scene(name));
  if (!joints.empty()) simulation.teleport(std::nullopt, joints);
  return world::build_planning_scene(test::snapshot(simulation), nullptr);
}

BasePlanRequest cylinder_request(const std::string& planner) {
  BasePlanRequest r;
  r.goal = {1.8, 0.55, std::numbers::pi / 2};
  r.planner = planner;
  r.seed = 7;
  return r;
}

// Every pose of the dense path is valid, the controls stay in their bounds and the path ends
// within the goal tolerance.
void expect_good_path(const PlanningScenePtr& scene, const BasePlanRequest& r,
                      const BasePlanResult& result) {
  ASSERT_TRUE(result.success) << result.error;
  EXPECT_EQ(result.path.size(), result.controls.size() + 1);
  EXPECT_EQ(result.path_states, result.path.size());
  EXPECT_GT(result.states_sampled, 0u);
  EXPECT_LE(result.goal_position_error, r.position_tolerance + 1e-9);
  EXPECT_LE(result.goal_yaw_error, r.yaw_tolerance + 1e-9);
  BaseCollisionChecker checker(scene, r.collision);
  for (const auto& pose : result.dense) EXPECT_TRUE(checker.valid(pose)) << pose.x << " " << pose.y;
  for (const auto& c : result.controls) {
    EXPECT_GE(c.twist.v, r.reverse ? -r.max_v - 1e-9 : -1e-9);
    EXPECT_LE(c.twist.v, r.max_v + 1e-9);
    EXPECT_LE(std::abs(c.twist.omega), r.max_omega + 1e-9);
    EXPECT_GT(c.duration, 0.0);
  }
  EXPECT_GT(result.path_length, 2.0);  // the chord is 1.88 m and the cylinder is in the way
  EXPECT_GT(result.trajectory.duration(), result.path_length / r.max_v);
}

}  // namespace

TEST(BaseCollision, TheWholeRobotIsCheckedNotAPoint) {
  const auto scene = planning_scene("cylinder");
  BaseCollisionChecker checker(scene, {});
  EXPECT_TRUE(checker.valid({0, 0, 0}));
  EXPECT_FALSE(checker.valid({1.0, 0, 0}));
  const auto contacts = checker.contacts({1.0, 0, 0});
  ASSERT_FALSE(contacts.empty());
  EXPECT_NE(contacts.front().find("object:"), std::string::npos);
  // The cylinder's surface is at x = 0.8: the chassis's front (about 0.26 m ahead of base_link)
  // reaches it from x = 0.5 on, its back only from much closer when turned round.
  EXPECT_FALSE(checker.valid({0.56, 0, 0}));
  EXPECT_TRUE(checker.valid({0.40, 0, 0}));
  EXPECT_GT(checker.footprint_radius(), 0.25);
}

TEST(BaseCollision, TheArmPostureChangesTheFootprint) {
  const auto folded = planning_scene("cylinder");
  // The arm stretched out to the robot's left (+y), level with the cylinder.
  const auto stretched =
      planning_scene("cylinder", {{"shoulder_base", 1.5708}, {"shoulder_pitch", 1.5}});
  BaseCollisionChecker a(folded, {});
  BaseCollisionChecker b(stretched, {});
  EXPECT_GT(b.footprint_radius(), a.footprint_radius() + 0.1);
  // Beside the cylinder, facing -x so the robot's left points at it.
  const Pose2D beside{1.0, -0.62, std::numbers::pi};
  EXPECT_TRUE(a.valid(beside));
  EXPECT_FALSE(b.valid(beside));
}

class ControlPlanners : public ::testing::TestWithParam<std::string> {};

TEST_P(ControlPlanners, SolveTheThesisCylinderProblem) {
  const auto scene = planning_scene("cylinder");
  const auto r = cylinder_request(GetParam());
  const auto result = plan_base(scene, r);
  expect_good_path(scene, r, result);
  EXPECT_EQ(result.mode, "control");
}

INSTANTIATE_TEST_SUITE_P(All, ControlPlanners, ::testing::ValuesIn(kinodynamic_planner_names()));

TEST(BasePlanner, DubinsAndReedsSheppPathsEndExactlyAtTheGoal) {
  const auto scene = planning_scene("cylinder");
  for (auto mode : {BasePlanRequest::Mode::dubins, BasePlanRequest::Mode::reeds_shepp}) {
    auto r = cylinder_request("RRTConnect");
    r.mode = mode;
    r.reverse = mode == BasePlanRequest::Mode::reeds_shepp;
    const auto result = plan_base(scene, r);
    expect_good_path(scene, r, result);
    // The curves are integrated exactly: the end is the goal.
    EXPECT_LT(result.goal_position_error, 1e-6);
    EXPECT_LT(result.goal_yaw_error, 1e-6);
    // Arcs never turn tighter than the turning radius.
    for (const auto& c : result.controls) {
      if (c.twist.omega != 0.0) {
        EXPECT_NEAR(std::abs(c.twist.v / c.twist.omega), r.turning_radius, 1e-9);
      }
    }
  }
}

TEST(BasePlanner, TheSameSeedGivesTheSamePath) {
  const auto scene = planning_scene("cylinder");
  const auto a = plan_base(scene, cylinder_request("RRT"));
  const auto b = plan_base(scene, cylinder_request("RRT"));
  ASSERT_TRUE(a.success && b.success);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t k = 0; k < a.path.size(); ++k) EXPECT_EQ(a.path[k].x, b.path[k].x);
}

TEST(BasePlanner, PathsAreCheckedBetweenThePlannersStates) {
  // One-second propagation steps check states up to a metre apart, enough to clip the cylinder
  // between them (6 of these 40 seeds would): what is returned holds the padding every centimetre,
  // and what does not is refused saying so.
  const auto scene = planning_scene("cylinder");
  int solved = 0;
  int refused = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    auto r = cylinder_request("RRT");
    r.seed = seed;
    r.propagation_step = 1.0;
    r.integration_step = 0.05;
    r.max_control_steps = 4;
    const auto result = plan_base(scene, r);
    if (!result.success) {
      if (result.error.find("between the states") != std::string::npos) ++refused;
      continue;
    }
    ++solved;
    BaseCollisionChecker checker(scene, r.collision);
    for (const auto& pose : dense_path(result.path, result.controls, 0.005)) {
      ASSERT_TRUE(checker.valid(pose)) << "seed " << seed << " at " << pose.x << ", " << pose.y;
    }
    for (const auto& pose : result.closing) ASSERT_TRUE(checker.valid(pose)) << "seed " << seed;
  }
  EXPECT_GT(solved, 0);
  EXPECT_GT(refused, 0);  // the coarse checks alone would have returned these
}

TEST(BasePlanner, DubinsRRTConnectAlwaysEnds) {
  // This start once made RRTConnect's connect step add copies of one state forever (its loop
  // never checks the termination condition): the worker hung, and with it the server's shutdown.
  const auto scene = planning_scene("empty");
  BasePlanRequest r;
  r.mode = BasePlanRequest::Mode::dubins;
  r.planner = "RRTConnect";
  r.start = Pose2D{-0.21938145353255928, 0.20846024216233955, 1.6354026376550066};
  r.goal = {0.5, 0.2, 0.4};
  for (unsigned seed = 0; seed < 8; ++seed) {
    r.seed = seed;
    const auto result = plan_base(scene, r);
    EXPECT_TRUE(result.success) << "seed " << seed << ": " << result.error;
    EXPECT_LT(result.planning_time, 1.0) << "seed " << seed;
  }
}

TEST(BaseTrajectory, TheClosingMotionTurnsDrivesAndTurns) {
  const auto forwards = closing_motion({0, 0, 0}, {0.03, 0.03, 1.0});
  ASSERT_GT(forwards.size(), 3u);
  EXPECT_EQ(forwards.front().x, 0.0);
  EXPECT_NEAR(forwards.back().x, 0.03, 1e-12);
  EXPECT_NEAR(forwards.back().y, 0.03, 1e-12);
  EXPECT_NEAR(forwards.back().theta, 1.0, 1e-12);
  for (std::size_t k = 1; k < forwards.size(); ++k) {
    const auto& a = forwards[k - 1];
    const auto& b = forwards[k];
    EXPECT_LE(std::hypot(b.x - a.x, b.y - a.y), 0.01 + 1e-12);
    EXPECT_LE(std::abs(wrap_angle(b.theta - a.theta)), 0.01 + 1e-12);
  }
  // A goal behind is reached backwards, without turning round.
  const auto backwards = closing_motion({0, 0, 0}, {-0.05, 0, 0});
  for (const auto& p : backwards) EXPECT_NEAR(p.theta, 0.0, 1e-12);
  EXPECT_NEAR(backwards.back().x, -0.05, 1e-12);
}

TEST(BasePlanner, BadRequestsAreRefusedBeforePlanning) {
  const auto scene = planning_scene("cylinder");
  auto code_of = [&](const BasePlanRequest& r) {
    try {
      prepare_base_plan(scene, r);
    } catch (const PlanRequestError& error) {
      return std::string(porthos::to_string(error.code()));
    }
    return std::string("accepted");
  };
  EXPECT_EQ(code_of(cylinder_request("RRT")), "accepted");
  EXPECT_EQ(code_of(cylinder_request("NoSuchPlanner")), "unknown_planner");
  auto r = cylinder_request("RRT");
  r.goal = {1.0, 0.0, 0.0};
  EXPECT_EQ(code_of(r), "goal_in_collision");
  r = cylinder_request("RRT");
  r.start = Pose2D{1.0, 0.1, 0.0};
  EXPECT_EQ(code_of(r), "start_in_collision");
  r = cylinder_request("RRT");
  r.bounds = Bounds2D{-1, 1, -1, 1};
  EXPECT_EQ(code_of(r), "goal_out_of_bounds");
  r.bounds = Bounds2D{1, -1, -1, 1};
  EXPECT_EQ(code_of(r), "invalid_bounds");
  r = cylinder_request("RRT");
  r.params = {{"no_such_parameter", "2"}};
  EXPECT_EQ(code_of(r), "invalid_parameter");
  r = cylinder_request("RRT");
  r.timeout = 0;
  EXPECT_EQ(code_of(r), "invalid_value");
}

TEST(BasePlanner, WallsAroundTheSceneBoundThePlane) {
  const auto scene = planning_scene("narrow_passage");
  BasePlanRequest r;
  r.goal = {17, 17, -std::numbers::pi};
  r.planner = "RRT";
  r.timeout = 0.05;  // only the bounds matter here
  const auto result = plan_base(scene, r);
  EXPECT_NEAR(result.bounds.x_low, -0.3, 0.35);
  EXPECT_NEAR(result.bounds.x_high, 20.3, 0.35);
  EXPECT_NEAR(result.bounds.y_low, -0.3, 0.35);
  EXPECT_NEAR(result.bounds.y_high, 20.3, 0.35);
}

TEST(BaseTrajectory, TimingStaysWithinTheLimitsAndIsContinuous) {
  // A line, an arc and a turn in place.
  const std::vector<Pose2D> states = {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  std::vector<Pose2D> s = {{0, 0, 0}};
  std::vector<BaseControl> controls = {{{1.0, 0.0}, 1.0}, {{0.5, 0.5}, 2.0}, {{0.0, 0.7}, 1.0}};
  for (const auto& c : controls) s.push_back(integrate_twist(s.back(), c.twist, c.duration));
  const auto dense = dense_path(s, controls, 0.05);
  BaseMotionLimits limits;
  const auto t = time_parameterize(dense, limits);
  ASSERT_EQ(t.poses.size(), dense.size());
  EXPECT_EQ(t.twists.front().v, 0.0);
  EXPECT_EQ(t.twists.back().v, 0.0);
  for (std::size_t k = 0; k < t.twists.size(); ++k) {
    EXPECT_LE(t.twists[k].v, limits.max_v + 1e-9);
    EXPECT_LE(std::abs(t.twists[k].omega), limits.max_omega + 1e-9);
    if (k > 0) {
      const double dt = t.time[k] - t.time[k - 1];
      ASSERT_GT(dt, 0.0);
      // Forward differences, as the tracker interpolates the twists: kinks included.
      EXPECT_LE(std::abs(t.twists[k].v - t.twists[k - 1].v) / dt, limits.max_accel * (1 + 1e-9));
      EXPECT_LE(std::abs(t.twists[k].omega - t.twists[k - 1].omega) / dt,
                limits.max_alpha * (1 + 1e-9));
    }
  }
  // Slower than full speed everywhere: 1 m + 1 m of arc + 0.7 rad in place.
  EXPECT_GT(t.duration(), 1.0 + 1.0 / 0.785 + 0.7 / 0.785);
  EXPECT_NEAR(t.pose_at(t.duration()).x, s.back().x, 1e-9);
}

TEST(BaseTrajectory, RandomCurvatureChangesKeepTheAccelerationLimits) {
  // Planner-like control sequences: every change of control is a kink in curvature.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> v(-1.0, 1.0), w(-0.785, 0.785), d(0.1, 1.5);
  BaseMotionLimits limits;
  limits.max_accel = 0.7 * 0.5;  // the executor's 70 % of the drive's limits
  limits.max_alpha = 0.7 * 1.5;
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Pose2D> states = {{0, 0, 0}};
    std::vector<BaseControl> controls;
    for (int c = 0; c < 6; ++c) {
      controls.push_back({{v(rng), w(rng)}, d(rng)});
      states.push_back(
          integrate_twist(states.back(), controls.back().twist, controls.back().duration));
    }
    const auto t = time_parameterize(dense_path(states, controls, 0.05), limits);
    for (std::size_t k = 1; k < t.twists.size(); ++k) {
      const double dt = t.time[k] - t.time[k - 1];
      if (dt <= 0.0) continue;
      worst = std::max(worst, std::abs(t.twists[k].v - t.twists[k - 1].v) / dt / limits.max_accel);
      worst = std::max(worst,
                       std::abs(t.twists[k].omega - t.twists[k - 1].omega) / dt / limits.max_alpha);
    }
  }
  EXPECT_LE(worst, 1.0 + 1e-9);
  EXPECT_GT(worst, 0.9);  // and the limits are used
}

TEST(BaseCollision, TheOctoMapIsProjectedToTheFloor) {
  // Something seen only at 0.35-0.45 m (and floor readings below it) at (1, 0): projected, it
  // blocks its whole column; floor readings block nothing; without the option it is ignored.
  auto tree = std::make_shared<octomap::OcTree>(0.03);
  for (double x = 0.9; x < 1.1; x += 0.03) {
    for (double y = -0.1; y < 0.1; y += 0.03) {
      for (double z = 0.35; z < 0.45; z += 0.03) tree->updateNode(octomap::point3d(x, y, z), true);
      tree->updateNode(octomap::point3d(x, y, 0.01), true);  // floor readings are ignored
    }
  }
  auto scene = std::make_shared<PlanningScene>(*planning_scene("empty"));
  scene->octree = tree;
  BaseCollisionOptions without;
  BaseCollisionOptions with;
  with.octomap = true;
  BaseCollisionChecker blind(scene, without);
  BaseCollisionChecker seeing(scene, with);
  const Pose2D over{1.0, 0.0, 0.0};
  EXPECT_TRUE(blind.valid(over));
  EXPECT_FALSE(seeing.valid(over));
  EXPECT_EQ(seeing.contacts(over), std::vector<std::string>{"octomap"});
  EXPECT_TRUE(seeing.valid({0.0, 0.0, 0.0}));
  EXPECT_TRUE(seeing.valid({1.0, 1.0, 0.0}));
}

TEST(SafeDubins, MatchesOmplWhereOmplWorksAndNeverAborts) {
  auto space = std::make_shared<SafeDubinsStateSpace>(0.5);
  auto& safe = *space;
  ompl::base::DubinsStateSpace reference(0.5);
  ompl::base::ScopedState<ompl::base::SE2StateSpace> a(space), b(space);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> xy(-5.0, 5.0), yaw(-3.14, 3.14);
  for (int i = 0; i < 2000; ++i) {
    a->setXY(xy(rng), xy(rng));
    a->setYaw(yaw(rng));
    b->setXY(xy(rng), xy(rng));
    b->setYaw(yaw(rng));
    EXPECT_NEAR(safe.distance(a.get(), b.get()), reference.distance(a.get(), b.get()), 1e-7);
  }
  // The reproducer: headings 1e-7 rad off the line between the states made OMPL abort.
  a->setXY(1, 1);
  a->setYaw(0.7853985);
  b->setXY(4, 4);
  b->setYaw(0.7853985);
  EXPECT_NEAR(safe.distance(a.get(), b.get()), 3 * std::sqrt(2.0), 1e-5);
  for (double offset : {1e-8, 1e-7, 3e-7, 5e-7, 1e-6}) {
    a->setXY(0.3, 0);
    a->setYaw(offset);
    b->setXY(20.3, 0);
    b->setYaw(-offset);
    ompl::base::ScopedState<ompl::base::SE2StateSpace> mid(space);
    safe.interpolate(a.get(), b.get(), 1.0 - 1e-9, mid.get());
    EXPECT_NEAR(mid->getX(), 20.3, 1e-5) << offset;
    EXPECT_NEAR(mid->getY(), 0.0, 1e-5) << offset;
  }
}

// The Reeds-Shepp plans use OMPL's space as it is: its words assert their own closed forms, which
// hold to rounding for the inputs planning makes (finite, tens of turning radii). This probes
// them where Dubins failed: headings a hair off the line between the states, states a hair
// apart, headings at +-pi, and random pairs. An assertion would abort this test.
TEST(ReedsShepp, OmplNeverAbortsOnPlanningInputs) {
  auto space = std::make_shared<ompl::base::ReedsSheppStateSpace>(0.5);
  ompl::base::ScopedState<ompl::base::SE2StateSpace> a(space), b(space), mid(space);
  const auto probe = [&](double ax, double ay, double ayaw, double bx, double by, double byaw) {
    a->setXY(ax, ay);
    a->setYaw(ayaw);
    b->setXY(bx, by);
    b->setYaw(byaw);
    const double d = space->distance(a.get(), b.get());
    ASSERT_TRUE(std::isfinite(d));
    ASSERT_GE(d + 1e-9, std::hypot(bx - ax, by - ay));  // never shorter than the straight line
    space->interpolate(a.get(), b.get(), 0.5, mid.get());
    ASSERT_TRUE(std::isfinite(mid->getX()) && std::isfinite(mid->getY()));
  };
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> xy(-20.0, 20.0), yaw(-std::numbers::pi, std::numbers::pi);
  for (int i = 0; i < 20000; ++i) {
    ASSERT_NO_FATAL_FAILURE(probe(xy(rng), xy(rng), yaw(rng), xy(rng), xy(rng), yaw(rng)));
  }
  for (const double offset : {0.0, 1e-9, 1e-8, 1e-7, 3e-7, 5e-7, 1e-6, 1e-5}) {
    for (const double heading : {0.0, 0.7853985, std::numbers::pi / 2, 3.0, std::numbers::pi}) {
      const double c = std::cos(heading), s = std::sin(heading);
      for (const double length : {1e-9, 1e-6, 0.01, 1.0, 3.0, 20.0}) {
        const double bx = 0.3 + length * c, by = length * s;
        ASSERT_NO_FATAL_FAILURE(probe(0.3, 0.0, heading + offset, bx, by, heading - offset));
        ASSERT_NO_FATAL_FAILURE(probe(0.3, 0.0, heading + offset, bx, by, heading + offset));
        ASSERT_NO_FATAL_FAILURE(probe(0.3, 0.0, heading, bx, by, -heading + offset));
      }
    }
  }
  ASSERT_NO_FATAL_FAILURE(probe(1, 1, 0.7853985, 4, 4, 0.7853985));  // Dubins's reproducer
  ASSERT_NO_FATAL_FAILURE(probe(1, 1, 0.5, 1, 1, 0.5));              // no motion
}

TEST(SafeDubins, TheRestOfACurveIsTheCurveFromWhereItGotTo) {
  // What lets RRTConnect's connect step make progress: a state part-way along the shortest curve
  // is (1 - t) of its length from the goal. A pure arc once came out as a full extra turn from
  // a state on it, and the planner added copies of one state forever.
  auto space = std::make_shared<SafeDubinsStateSpace>(0.5);
  ompl::base::ScopedState<ompl::base::SE2StateSpace> a(space), b(space), mid(space);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> xy(-2.0, 2.0), yaw(-3.14, 3.14), fraction(0.01, 0.99);
  const auto check = [&] {
    const double d = space->distance(a.get(), b.get());
    for (int k = 0; k < 5; ++k) {
      const double t = fraction(rng);
      space->interpolate(a.get(), b.get(), t, mid.get());
      ASSERT_NEAR(space->distance(mid.get(), b.get()), (1 - t) * d, 1e-6 + 1e-6 * d)
          << "from (" << a->getX() << ", " << a->getY() << ", " << a->getYaw() << ") to ("
          << b->getX() << ", " << b->getY() << ", " << b->getYaw() << ") at " << t;
    }
  };
  for (int i = 0; i < 2000; ++i) {
    a->setXY(xy(rng), xy(rng));
    a->setYaw(yaw(rng));
    b->setXY(xy(rng), xy(rng));
    b->setYaw(yaw(rng));
    check();
  }
  // Goals on the start's turning circles: pure arcs, the degenerate case.
  for (int i = 0; i < 500; ++i) {
    a->setXY(xy(rng), xy(rng));
    a->setYaw(yaw(rng));
    const double turn = fraction(rng) * 6.0 * (i % 2 ? 1 : -1);
    const double cx = a->getX() - 0.5 * std::sin(a->getYaw()) * (turn > 0 ? 1 : -1);
    const double cy = a->getY() + 0.5 * std::cos(a->getYaw()) * (turn > 0 ? 1 : -1);
    const double heading = a->getYaw() + turn;
    b->setXY(cx + 0.5 * std::sin(heading) * (turn > 0 ? 1 : -1),
             cy - 0.5 * std::cos(heading) * (turn > 0 ? 1 : -1));
    b->setYaw(std::remainder(heading, 2 * std::numbers::pi));
    check();
  }
}

TEST(BasePlanner, DubinsPlansFromAnywhere) {
  // Starts a little off the origin made OMPL 1.5.2 abort (an assertion in dubinsLSL/RSR).
  const auto cylinder = planning_scene("cylinder");
  const auto empty = planning_scene("empty");
  for (const Pose2D start : {Pose2D{0.2, 0, 0}, Pose2D{0.3, 0, 0}, Pose2D{0.2, 0.0, 1e-7}}) {
    BasePlanRequest r;
    r.mode = BasePlanRequest::Mode::dubins;
    r.goal = {1.8, 0.55, std::numbers::pi / 2};
    r.start = start;
    r.seed = 1;
    r.timeout = 2;
    // The cylinder leaves a forward-only base no room to turn from here: a clear failure.
    const auto blocked = plan_base(cylinder, r);
    EXPECT_FALSE(blocked.success);
    EXPECT_FALSE(blocked.error.empty());
    r.goal = {4.0, 4.0, 0.7853985};
    const auto result = plan_base(empty, r);
    EXPECT_TRUE(result.success) << result.error << " from " << start.x << " " << start.theta;
    EXPECT_LT(result.goal_position_error, 1e-3);
  }
}
