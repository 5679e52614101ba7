// Controller behaviour on the real model: arm PIDs, the drive, watchdog, reset, determinism.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "control/base_tracking.hpp"
#include "test_support.hpp"

using namespace porthos;

namespace {

sim::ArmTargetsCommand arm_targets(std::map<std::string, double> positions) {
  sim::ArmTargetsCommand command;
  command.positions = std::move(positions);
  return command;
}

sim::BaseVelocityCommand drive(double v, double omega, std::optional<double> duration) {
  return {{v, omega}, duration};
}

void set_mode(sim::Simulation& simulation, ArmMode mode) {
  sim::ControlSettings settings;
  settings.arm_mode = mode;
  simulation.apply(settings);
}

// Mean measured twist over [from, to] s after the command starts.
planning::Twist2D mean_twist(sim::Simulation& simulation, double from, double to) {
  test::run(simulation, from);
  planning::Twist2D sum;
  int n = 0;
  const long steps = std::lround((to - from) / simulation.timestep());
  for (long i = 0; i < steps; ++i) {
    simulation.step();
    const auto twist = control::base_twist(simulation.data(), simulation.scene().robot);
    sum.v += twist.v;
    sum.omega += twist.omega;
    ++n;
  }
  return {sum.v / n, sum.omega / n};
}

}  // namespace

TEST(Controllers, StandingStillNothingDriftsFor60Seconds) {
  sim::Simulation simulation(test::scene());
  test::run(simulation, 0.5);  // settle on the contacts
  const auto start = test::snapshot(simulation);
  test::run(simulation, 60.0);
  const auto end = test::snapshot(simulation);
  const double drift =
      std::hypot(end.base_pose.x - start.base_pose.x, end.base_pose.y - start.base_pose.y,
                 end.base_height - start.base_height);
  EXPECT_LT(drift, 1e-3);
  EXPECT_LT(std::abs(end.base_pose.theta - start.base_pose.theta), 1e-3);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_NEAR(end.joints[i].position, end.joints[i].target, 0.01) << i;
  }
}

TEST(Controllers, EveryArmJointReachesItsTargetInBothModes) {
  const std::map<std::string, double> goal = {
      {"shoulder_base", 0.8}, {"shoulder_pitch", 0.7}, {"shoulder_yaw", -0.8}, {"elbow_pitch", 1.0},
      {"wrist_roll", 1.0},    {"wrist_yaw", -0.8},     {"wrist_pitch", 0.9}};
  for (const ArmMode mode : {ArmMode::feedforward, ArmMode::thesis}) {
    sim::Simulation simulation(test::scene());
    set_mode(simulation, mode);
    simulation.apply(arm_targets(goal));
    test::run(simulation, 6.0);
    const auto state = test::snapshot(simulation);
    const auto& joints = simulation.scene().robot.joints();
    for (std::size_t i = 0; i < 7; ++i) {
      EXPECT_NEAR(state.joints[i].position, goal.at(joints[i].name), 0.02)
          << to_string(mode) << " " << joints[i].name;
    }
  }
}

TEST(Controllers, FeedforwardTracksBetterThanThesisGainsAlone) {
  double worst[2] = {0.0, 0.0};
  const ArmMode modes[2] = {ArmMode::feedforward, ArmMode::thesis};
  for (int k = 0; k < 2; ++k) {
    sim::Simulation simulation(test::scene());
    set_mode(simulation, modes[k]);
    simulation.apply(arm_targets({{"shoulder_pitch", 0.7}, {"elbow_pitch", 1.0}}));
    for (int i = 0; i < 2500; ++i) {
      simulation.step();
      const auto state = test::snapshot(simulation);
      for (std::size_t j = 0; j < 7; ++j) {
        worst[k] =
            std::max(worst[k], std::abs(state.joints[j].position - state.joints[j].reference));
      }
    }
  }
  EXPECT_LT(worst[0], 0.02);
  EXPECT_LT(worst[0] * 3, worst[1]);
}

TEST(Controllers, GripperOpensAndCloses) {
  sim::Simulation simulation(test::scene());
  simulation.apply(sim::GripperCommand{simulation.scene().robot.max_gripper_opening()});
  test::run(simulation, 2.5);
  EXPECT_NEAR(test::snapshot(simulation).gripper_opening, 0.034, 0.002);
  simulation.apply(sim::GripperCommand{0.02});
  test::run(simulation, 2.5);
  EXPECT_NEAR(test::snapshot(simulation).gripper_opening, 0.02, 0.002);
}

TEST(Controllers, BaseDrivesOneMetreStraight) {
  sim::Simulation simulation(test::scene());
  test::run(simulation, 0.5);
  simulation.apply(drive(0.5, 0.0, 2.0));
  test::run(simulation, 4.0);
  const auto state = test::snapshot(simulation);
  EXPECT_NEAR(state.base_pose.x, 1.0, 0.01);
  EXPECT_LT(std::abs(state.base_pose.y), 0.01);
  EXPECT_LT(std::abs(state.base_twist.v), 1e-3);  // stopped at the end of the duration
  EXPECT_EQ(state.base_command.last_stop, "duration");
}

TEST(Controllers, BaseTurnsNinetyDegreesInPlace) {
  sim::Simulation simulation(test::scene());
  test::run(simulation, 0.5);
  const double omega = 0.5;
  simulation.apply(drive(0.0, omega, (std::numbers::pi / 2) / omega));
  test::run(simulation, 5.0);
  const auto state = test::snapshot(simulation);
  EXPECT_NEAR(state.base_pose.theta, std::numbers::pi / 2, 0.05);
  EXPECT_LT(std::hypot(state.base_pose.x, state.base_pose.y), 0.05);
}

TEST(Controllers, MeasuredTwistFollowsCommandWithinTwoPercent) {
  const std::array<planning::Twist2D, 4> commands = {
      {{0.5, 0.0}, {0.0, 1.0}, {0.4, 0.4}, {0.2, -0.6}}};
  for (const auto& command : commands) {
    sim::Simulation simulation(test::scene());
    test::run(simulation, 0.5);
    simulation.apply(drive(command.v, command.omega, 10.0));
    const auto mean = mean_twist(simulation, 2.0, 6.0);
    EXPECT_NEAR(mean.v, command.v, 0.02 * std::max(std::abs(command.v), 0.5))
        << command.v << " " << command.omega;
    EXPECT_NEAR(mean.omega, command.omega, 0.02 * std::max(std::abs(command.omega), 0.5))
        << command.v << " " << command.omega;
  }
}

TEST(Controllers, WithoutSlipCompensationSkidSteeringUnderturns) {
  sim::Simulation simulation(test::scene());
  sim::ControlSettings config;
  config.slip_compensation = false;
  simulation.apply(config);
  test::run(simulation, 0.5);
  simulation.apply(drive(0.0, 1.0, 10.0));
  const auto mean = mean_twist(simulation, 2.0, 4.0);
  EXPECT_LT(mean.omega, 0.8);  // the unicycle model alone overstates rotation
}

// The default watchdog_timeout is 0.5 s of simulated time. At 0.3 m/s with the 1 m/s^2 ramps the
// base covers 0.045 m speeding up, 0.06 m cruising and 0.045 m braking: 0.15 m. A watchdog of
// 0.4 s or 0.6 s would give 0.12 m or 0.18 m.
TEST(Controllers, WatchdogStopsTheBaseWhenCommandsStop) {
  sim::Simulation simulation(test::scene());
  simulation.apply(drive(0.3, 0.0, std::nullopt));
  test::run(simulation, 0.48);
  EXPECT_TRUE(test::snapshot(simulation).base_command.active);
  test::run(simulation, 0.04);
  auto state = test::snapshot(simulation);
  EXPECT_FALSE(state.base_command.active);
  EXPECT_EQ(state.base_command.last_stop, "watchdog");
  test::run(simulation, 1.0);
  state = test::snapshot(simulation);
  EXPECT_LT(std::abs(state.base_twist.v), 1e-3);
  EXPECT_GT(state.base_pose.x, 0.135);
  EXPECT_LT(state.base_pose.x, 0.175);
}

TEST(Controllers, ResetRestoresAFreshStateBitForBit) {
  const auto scene = test::scene();
  sim::Simulation fresh(scene);
  test::run(fresh, 1.0);

  sim::Simulation used(scene);
  used.apply(drive(0.8, 1.5, 5.0));
  used.apply(arm_targets({{"shoulder_pitch", 1.4}, {"elbow_pitch", -1.4}}));
  test::run(used, 3.0);  // integrators wound up, slip learned, watchdog armed
  used.reset();
  test::run(used, 1.0);

  const mjModel& m = *scene->model;
  EXPECT_EQ(std::memcmp(fresh.data().qpos, used.data().qpos, sizeof(mjtNum) * m.nq), 0);
  EXPECT_EQ(std::memcmp(fresh.data().qvel, used.data().qvel, sizeof(mjtNum) * m.nv), 0);
  EXPECT_EQ(std::memcmp(fresh.data().ctrl, used.data().ctrl, sizeof(mjtNum) * m.nu), 0);
}

TEST(Controllers, SameCommandsGiveBitIdenticalStates) {
  const auto scene = test::scene("table_can");
  auto script = [](sim::Simulation& simulation) {
    simulation.apply(drive(0.3, -0.4, 2.0));
    test::run(simulation, 1.0);
    simulation.apply(arm_targets({{"shoulder_base", 0.5}, {"wrist_yaw", -0.3}}));
    test::run(simulation, 1.5);
  };
  sim::Simulation a(scene);
  sim::Simulation b(scene);
  script(a);
  script(b);
  const mjModel& m = *scene->model;
  EXPECT_EQ(std::memcmp(a.data().qpos, b.data().qpos, sizeof(mjtNum) * m.nq), 0);
  EXPECT_EQ(std::memcmp(a.data().qvel, b.data().qvel, sizeof(mjtNum) * m.nv), 0);
}

TEST(Controllers, OdometryFollowsGroundTruthOnAStraightRun) {
  sim::Simulation simulation(test::scene());
  simulation.apply(drive(0.5, 0.0, 3.0));
  test::run(simulation, 4.0);
  const auto state = test::snapshot(simulation);
  EXPECT_NEAR(state.odometry.x, state.base_pose.x, 0.01);
  EXPECT_NEAR(state.odometry.y, state.base_pose.y, 0.01);
}

TEST(Simulation, ADivergenceIsSurvivedAndLogged) {
  static bool handlers = (model::install_mujoco_handlers(), true);
  (void)handlers;
  const auto scene =
      model::load_scene(std::string(PORTHOS_TEST_SCENES) + "/unstable.xml", PORTHOS_MJCF_DIR);
  sim::Simulation simulation(scene);
  simulation.step();  // 1e11 m/s: MuJoCo flags the velocity at once
  auto state = test::snapshot(simulation);
  EXPECT_EQ(state.instability_resets, 1);
  ASSERT_EQ(state.event_count, 1u);
  EXPECT_EQ(state.events->back().kind, "diverged");
  EXPECT_NE(state.events->back().message.find("restored"), std::string::npos);
  EXPECT_GT(state.sim_time, 0.0);  // time goes on
  for (double v : state.qvel) EXPECT_TRUE(std::isfinite(v));
  // It runs on: the box rests where it was, and the robot holds.
  test::run(simulation, 1.0);
  state = test::snapshot(simulation);
  EXPECT_EQ(state.instability_resets, 1);
  EXPECT_NEAR(state.base_pose.x, 0.0, 0.01);
  for (double q : state.qpos) EXPECT_TRUE(std::isfinite(q));
}

// The tracking law alone on an ideal unicycle: off the path by 5 cm and 0.2 rad, it converges onto
// a path driven forwards and onto the same path driven backwards (Reeds-Shepp plans reverse).
TEST(Controllers, KanayamaTrackingConvergesForwardsAndInReverse) {
  for (const double v : {0.5, -0.5}) {
    for (const double omega : {0.0, 0.4}) {
      planning::Pose2D reference{0, 0, 0};
      planning::Pose2D actual{0, 0.05, 0.2};
      const double dt = 0.005;
      for (int i = 0; i < 1600; ++i) {  // 8 s
        const auto twist = control::kanayama(actual, reference, {v, omega}, {});
        actual.x += twist.v * std::cos(actual.theta) * dt;
        actual.y += twist.v * std::sin(actual.theta) * dt;
        actual.theta += twist.omega * dt;
        reference.x += v * std::cos(reference.theta) * dt;
        reference.y += v * std::sin(reference.theta) * dt;
        reference.theta += omega * dt;
      }
      EXPECT_LT(std::hypot(actual.x - reference.x, actual.y - reference.y), 0.005)
          << "v " << v << " omega " << omega;
      EXPECT_LT(std::abs(test::angle_difference(actual.theta, reference.theta)), 0.01)
          << "v " << v << " omega " << omega;
    }
  }
}
