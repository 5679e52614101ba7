// Facts of the MJCF model (mjcf/porthos.xml) against the data sheet (../shared/porthos/ROBOT.md).

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "test_support.hpp"

using namespace porthos;

namespace {

const mjModel& model_of(const model::ScenePtr& scene) { return *scene->model; }

}  // namespace

TEST(Model, EveryShippedSceneCompilesWithoutWarningsAndHasHome) {
  const auto names = model::list_scenes(PORTHOS_MJCF_DIR);
  ASSERT_EQ(names, (std::vector<std::string>{"cylinder", "empty", "narrow_passage", "table_can",
                                             "table_pick", "two_tables"}));
  for (const auto& name : names) {
    const auto loaded = test::scene(name.c_str());
    EXPECT_EQ(loaded->compiler_warnings, "") << name;
    EXPECT_GE(model::find_keyframe(model_of(loaded), "home"), 0) << name;
  }
}

TEST(Model, ArmJointNamesLimitsAndServoTorques) {
  const auto s = test::scene();
  struct Expected {
    const char* name;
    double lower, upper, effort, velocity;
  };
  const std::array<Expected, 9> expected = {{
      {"shoulder_base", -1.5708, 1.5708, 2.42, 7.48},
      {"shoulder_pitch", -1.4835, 1.4835, 5.88, 6.16},
      {"shoulder_yaw", -1.5708, 1.5708, 2.42, 3.74},
      {"elbow_pitch", -1.4835, 1.4835, 2.94, 6.16},
      {"wrist_roll", -1.5708, 1.5708, 0.54, 5.8177},
      {"wrist_yaw", -1.1345, 1.1345, 0.54, 5.8177},
      {"wrist_pitch", -1.1781, 1.1781, 0.54, 5.8177},
      {"claw_right", 0.0, 0.017, 5.5, 0.017},
      {"claw_left", -0.017, 0.0, 5.5, 0.017},
  }};
  const auto& joints = s->robot.joints();
  ASSERT_EQ(joints.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(joints[i].name, expected[i].name);
    EXPECT_DOUBLE_EQ(joints[i].lower, expected[i].lower) << expected[i].name;
    EXPECT_DOUBLE_EQ(joints[i].upper, expected[i].upper) << expected[i].name;
    EXPECT_DOUBLE_EQ(joints[i].effort, expected[i].effort) << expected[i].name;
    EXPECT_DOUBLE_EQ(joints[i].velocity, expected[i].velocity) << expected[i].name;
    // The actuator really is limited to the servo torque.
    const mjModel& m = model_of(s);
    EXPECT_TRUE(m.actuator_ctrllimited[joints[i].actuator_id]);
    EXPECT_EQ(joints[i].prismatic, i >= 7);
  }
  EXPECT_NEAR(s->robot.max_gripper_opening(), 0.034, 1e-12);
}

TEST(Model, MassesFollowTheDataSheet) {
  const auto s = test::scene();
  const mjModel& m = model_of(s);
  const auto mass = [&](const char* body) { return m.body_mass[mj_name2id(&m, mjOBJ_BODY, body)]; };
  EXPECT_NEAR(mass("link0"), 0.40583, 1e-9);
  EXPECT_NEAR(mass("link7"), 0.04349, 1e-9);
  EXPECT_NEAR(mass("claw1"), 0.0052092, 1e-9);
  EXPECT_NEAR(m.body_subtreemass[mj_name2id(&m, mjOBJ_BODY, "link0")], 1.04691, 1e-4);
  EXPECT_NEAR(mass("front_left_wheel_link"), 0.5, 1e-12);
  EXPECT_NEAR(mj_getTotalmass(&m), 17.41, 0.01);
}

TEST(Model, ForwardKinematicsAtZeroMatchesDataSheet) {
  const auto s = test::scene();
  sim::Simulation simulation(s);
  const mjModel& m = model_of(s);
  const mjData& d = simulation.data();
  const auto position = [&](const char* body) {
    const int id = mj_name2id(&m, mjOBJ_BODY, body);
    return std::array<double, 3>{d.xpos[3 * id], d.xpos[3 * id + 1], d.xpos[3 * id + 2]};
  };
  // ROBOT.md 2.5, variant A, base_link frame (the robot stands at the origin).
  const auto link7 = position("link7");
  EXPECT_NEAR(link7[0], 0.1820, 2e-4);
  EXPECT_NEAR(link7[1], 0.0018, 2e-4);
  EXPECT_NEAR(link7[2], 0.7959 - 0.00011, 3e-4);  // the base settles 0.1 mm into the floor
  const auto link4 = position("link4");
  EXPECT_NEAR(link4[2], 0.5720, 3e-4);
  const auto kinect = position("kinect_link");
  EXPECT_NEAR(kinect[0], 0.0681, 1e-4);
  EXPECT_NEAR(kinect[2], 0.9450, 3e-4);
}

TEST(Model, KinectCameraLooksAheadAndDown) {
  const auto s = test::scene();
  sim::Simulation simulation(s);
  const mjModel& m = model_of(s);
  const int cam = s->robot.kinect_camera();
  EXPECT_NEAR(m.cam_fovy[cam], 44.0, 1e-9);
  // The camera looks along its -z axis: about +45 degrees below the horizon, straight ahead.
  const mjtNum* r = simulation.data().cam_xmat + 9 * cam;
  const double view[3] = {-r[2], -r[5], -r[8]};
  EXPECT_NEAR(view[0], 0.705, 0.01);
  EXPECT_NEAR(view[1], 0.0, 0.01);
  EXPECT_NEAR(view[2], -0.709, 0.01);
}

TEST(Model, AtHomeOnlyTheWheelsTouchAnything) {
  for (const char* name : {"empty", "table_can"}) {
    const auto s = test::scene(name);
    sim::Simulation simulation(s);
    test::run(simulation, 0.5);
    const mjModel& m = model_of(s);
    const mjData& d = simulation.data();
    for (int i = 0; i < d.ncon; ++i) {
      const std::string a = mj_id2name(&m, mjOBJ_GEOM, d.contact[i].geom1);
      const std::string b = mj_id2name(&m, mjOBJ_GEOM, d.contact[i].geom2);
      const bool wheel_on_floor = a == "floor" && b.find("wheel") != std::string::npos;
      const bool can_on_table = (a == "table" && b == "can") || (a == "can" && b == "table");
      EXPECT_TRUE(wheel_on_floor || can_on_table) << name << ": " << a << " - " << b;
    }
  }
}

TEST(Model, SelfCollisionIsExcludedOnlyBetweenFingers) {
  const auto s = test::scene();
  const mjModel& m = model_of(s);
  ASSERT_EQ(m.nexclude, 1);
  // MuJoCo stores (body1 + 1) << 16 | (body2 + 1).
  const int body1 = (m.exclude_signature[0] >> 16) - 1;
  const int body2 = (m.exclude_signature[0] & 0xFFFF) - 1;
  const std::string a = mj_id2name(&m, mjOBJ_BODY, body1);
  const std::string b = mj_id2name(&m, mjOBJ_BODY, body2);
  EXPECT_TRUE((a == "claw1" && b == "claw2") || (a == "claw2" && b == "claw1")) << a << " " << b;
}

TEST(Model, SceneGeometry) {
  {
    const auto s = test::scene("cylinder");
    const mjModel& m = model_of(s);
    const int g = mj_name2id(&m, mjOBJ_GEOM, "cylinder_obstacle");
    ASSERT_GE(g, 0);
    EXPECT_NEAR(m.geom_size[3 * g], 0.20, 1e-12);
    EXPECT_NEAR(m.geom_pos[3 * g], 1.0, 1e-12);
  }
  {
    const auto s = test::scene("narrow_passage");
    sim::Simulation simulation(s);
    const auto state = test::snapshot(simulation);
    EXPECT_NEAR(state.base_pose.x, 1.0, 1e-6);
    EXPECT_NEAR(state.base_pose.y, 1.0, 1e-6);
  }
  {
    const auto s = test::scene("table_can");
    sim::Simulation simulation(s);
    test::run(simulation, 1.0);
    const mjModel& m = model_of(s);
    const int can = mj_name2id(&m, mjOBJ_BODY, "can");
    const mjtNum* p = simulation.data().xpos + 3 * can;
    EXPECT_NEAR(p[0], 0.48, 1e-3);
    EXPECT_NEAR(p[2] - 0.06, 0.38, 1e-3);  // standing on the table top
    EXPECT_GT(m.body_jntnum[can], 0);      // a free body
  }
}
