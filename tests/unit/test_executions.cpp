// The executors the simulation thread runs, on the real model: an arm trajectory followed to its
// goal or cancelled to a stop; a base plan driven to its goal or cancelled.

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "execution/arm_execution.hpp"
#include "execution/base_execution.hpp"
#include "porthos/planning/base_planner.hpp"
#include "test_support.hpp"
#include "world/planning_scene_builder.hpp"

using namespace porthos;

namespace {

// Records what an execution reports.
template <class Listener>
class Recorder : public Listener {
 public:
  void started(double t) override { started_at = t; }
  void progress(const typename Listener::ProgressType& p) override { last_progress = p; }
  void sample(double, const typename Listener::SampleType&,
              const typename Listener::SampleType&) override {
    ++samples;
  }
  void finished(const typename Listener::OutcomeType& o) override { outcome = o; }

  std::optional<double> started_at;
  std::optional<typename Listener::ProgressType> last_progress;
  int samples = 0;
  std::optional<typename Listener::OutcomeType> outcome;
};

using ArmRecorder = Recorder<execution::ArmExecutionListener>;
using BaseRecorder = Recorder<execution::BaseExecutionListener>;

// The seven arm joints from where they are to `goal`, timed within their limits.
planning::Trajectory arm_move(const sim::Simulation& simulation, const std::vector<double>& goal) {
  const auto& joints = simulation.scene().robot.joints();
  std::vector<double> start;
  planning::TimingLimits limits;
  for (std::size_t i = 0; i < 7; ++i) {
    start.push_back(simulation.data().qpos[joints[i].qpos_adr]);
    limits.velocity.push_back(joints[i].velocity);
    limits.acceleration.push_back(joints[i].acceleration);
  }
  return planning::time_parameterize({start, goal}, limits);
}

std::vector<std::size_t> arm_indices() { return {0, 1, 2, 3, 4, 5, 6}; }

void run_until_done(sim::Simulation& simulation, const std::function<bool()>& done,
                    double limit_s) {
  const int steps = static_cast<int>(limit_s / simulation.timestep());
  for (int i = 0; i < steps && !done(); ++i) simulation.step();
}

}  // namespace

TEST(ArmExecution, FollowsTheTrajectoryToItsGoal) {
  sim::Simulation simulation(test::scene());
  const std::vector<double> goal = {0.4, 0.5, -0.3, 0.8, 0.2, -0.4, 0.3};
  auto recorder = std::make_shared<ArmRecorder>();
  simulation.start_arm_execution(std::make_unique<execution::ArmExecution>(
      arm_move(simulation, goal), arm_indices(), recorder));
  EXPECT_THROW(simulation.start_arm_execution(std::make_unique<execution::ArmExecution>(
                   arm_move(simulation, goal), arm_indices(), nullptr)),
               Error);  // one at a time
  run_until_done(
      simulation, [&] { return recorder->outcome.has_value(); }, 10.0);
  ASSERT_TRUE(recorder->outcome);
  const auto& o = *recorder->outcome;
  EXPECT_EQ(o.status, execution::ExecutionStatus::succeeded) << o.error;
  EXPECT_LE(o.goal_error, execution::ArmExecution::kSettleTolerance);
  EXPECT_LT(o.max_tracking_error, 0.005);  // feedforward: ~5 mrad at most (README)
  EXPECT_GT(o.duration, o.trajectory_duration);
  EXPECT_TRUE(o.contacts.empty());
  EXPECT_GT(recorder->samples, 10);
  EXPECT_FALSE(simulation.arm_executing());
  const auto& joints = simulation.scene().robot.joints();
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_NEAR(simulation.data().qpos[joints[i].qpos_adr], goal[i], 0.01) << joints[i].name;
  }
}

TEST(ArmExecution, CancelBrakesToAStopShortOfTheGoal) {
  sim::Simulation simulation(test::scene());
  auto recorder = std::make_shared<ArmRecorder>();
  auto execution = std::make_unique<execution::ArmExecution>(
      arm_move(simulation, {1.5, 0, 0, 0, 0, 0, 0}), arm_indices(), recorder);
  const auto id = execution->id();
  simulation.start_arm_execution(std::move(execution));
  test::run(simulation, 0.4);
  EXPECT_FALSE(simulation.cancel_arm_execution(execution::next_execution_id()));  // another one
  EXPECT_TRUE(simulation.cancel_arm_execution(id));
  run_until_done(
      simulation, [&] { return recorder->outcome.has_value(); }, 5.0);
  ASSERT_TRUE(recorder->outcome);
  EXPECT_EQ(recorder->outcome->status, execution::ExecutionStatus::canceled);
  test::run(simulation, 0.5);
  const auto state = test::snapshot(simulation);
  EXPECT_LT(std::abs(state.joints[0].velocity), 0.02);
  EXPECT_GT(state.joints[0].position, 0.05);
  EXPECT_LT(state.joints[0].position, 1.4);
}

TEST(ArmExecution, CancelBrakesAlongThePath) {
  // A diagonal in shoulder_base (4 rad/s^2) and wrist_roll (8 rad/s^2): braking each joint at its
  // own limit from full speed would leave the line q0 = q4 by ~0.15 rad.
  sim::Simulation simulation(test::scene());
  const auto trajectory = arm_move(simulation, {1.2, 0, 0, 0, 1.2, 0, 0});
  auto recorder = std::make_shared<ArmRecorder>();
  auto execution = std::make_unique<execution::ArmExecution>(trajectory, arm_indices(), recorder);
  const auto id = execution->id();
  simulation.start_arm_execution(std::move(execution));
  test::run(simulation, 0.5 * trajectory.duration());
  const auto moving = test::snapshot(simulation);
  ASSERT_GT(std::abs(moving.joints[0].velocity), 0.8);
  ASSERT_TRUE(simulation.cancel_arm_execution(id));
  double worst = 0.0;  // rad, the largest distance from the line while braking
  const auto& joints = simulation.scene().robot.joints();
  run_until_done(
      simulation,
      [&] {
        const auto* q = simulation.data().qpos;
        worst = std::max(worst, std::abs(q[joints[0].qpos_adr] - q[joints[4].qpos_adr]));
        return recorder->outcome.has_value();
      },
      5.0);
  ASSERT_TRUE(recorder->outcome);
  EXPECT_EQ(recorder->outcome->status, execution::ExecutionStatus::canceled);
  test::run(simulation, 0.3);
  const auto state = test::snapshot(simulation);
  EXPECT_LT(std::abs(state.joints[0].velocity), 0.02);
  EXPECT_LT(state.joints[0].position, 1.15);  // stopped short of the goal
  EXPECT_NEAR(state.joints[0].position, state.joints[4].position, 0.01);
  EXPECT_LT(worst, 0.02);  // tracking error included
}

TEST(ArmExecution, AResetEndsItAsFailed) {
  sim::Simulation simulation(test::scene());
  auto recorder = std::make_shared<ArmRecorder>();
  simulation.start_arm_execution(std::make_unique<execution::ArmExecution>(
      arm_move(simulation, {1.0, 0, 0, 0, 0, 0, 0}), arm_indices(), recorder));
  test::run(simulation, 0.2);
  simulation.reset();
  ASSERT_TRUE(recorder->outcome);
  EXPECT_EQ(recorder->outcome->status, execution::ExecutionStatus::failed);
  EXPECT_FALSE(simulation.arm_executing());
}

namespace {

std::shared_ptr<const planning::BasePlanResult> dubins_plan(sim::Simulation& simulation,
                                                            planning::Pose2D goal) {
  const auto scene = world::build_planning_scene(test::snapshot(simulation), nullptr);
  planning::BasePlanRequest request;
  request.mode = planning::BasePlanRequest::Mode::dubins;
  request.goal = goal;
  request.seed = 3;
  auto result = planning::plan_base(scene, request);
  EXPECT_TRUE(result.success) << result.error;
  return std::make_shared<const planning::BasePlanResult>(std::move(result));
}

execution::BaseExecutionSettings settings_for(const planning::BasePlanResult& plan) {
  execution::BaseExecutionSettings settings;
  settings.goal = plan.goal;
  return settings;
}

}  // namespace

TEST(BaseExecution, DrivesThePlanToItsGoal) {
  sim::Simulation simulation(test::scene());
  const auto plan = dubins_plan(simulation, {1.2, 0.6, 0.5});
  auto recorder = std::make_shared<BaseRecorder>();
  simulation.start_base_execution(
      std::make_unique<execution::BaseExecution>(plan, settings_for(*plan), recorder));
  run_until_done(
      simulation, [&] { return recorder->outcome.has_value(); }, 60.0);
  ASSERT_TRUE(recorder->outcome);
  const auto& o = *recorder->outcome;
  EXPECT_EQ(o.status, execution::ExecutionStatus::succeeded) << o.error;
  EXPECT_LT(o.position_error, 0.02);
  EXPECT_LT(o.yaw_error, 0.02);
  EXPECT_LT(o.max_cross_track_error, 0.1);
  EXPECT_TRUE(o.contacts.empty());
  EXPECT_FALSE(simulation.base_executing());
}

TEST(BaseExecution, TheArmAndTheBaseDoNotExecuteAtOnce) {
  // A base plan's footprint is checked for the arm's posture at planning: no arm motion meanwhile,
  // and no base plan while the arm moves.
  sim::Simulation simulation(test::scene());
  const auto plan = dubins_plan(simulation, {1.0, 0.0, 0.0});
  simulation.start_base_execution(std::make_unique<execution::BaseExecution>(
      plan, settings_for(*plan), std::make_shared<BaseRecorder>()));
  try {
    simulation.start_arm_execution(
        std::make_unique<execution::ArmExecution>(arm_move(simulation, {0.2, 0, 0, 0, 0, 0, 0}),
                                                  arm_indices(), std::make_shared<ArmRecorder>()));
    ADD_FAILURE() << "an arm execution started while the base executes";
  } catch (const Error& error) {
    EXPECT_EQ(error.code(), ErrorCode::base_busy);
  }
  ASSERT_TRUE(simulation.cancel_base_execution(std::nullopt));
  sim::Simulation other(test::scene());
  other.start_arm_execution(std::make_unique<execution::ArmExecution>(
      arm_move(other, {0.2, 0, 0, 0, 0, 0, 0}), arm_indices(), std::make_shared<ArmRecorder>()));
  try {
    other.start_base_execution(std::make_unique<execution::BaseExecution>(
        dubins_plan(other, {1.0, 0.0, 0.0}), settings_for(*plan),
        std::make_shared<BaseRecorder>()));
    ADD_FAILURE() << "a base execution started while the arm executes";
  } catch (const Error& error) {
    EXPECT_EQ(error.code(), ErrorCode::arm_busy);
  }
}

TEST(BaseExecution, CancelStopsTheBaseAndOnlyTheExecutionItNames) {
  sim::Simulation simulation(test::scene());
  const auto plan = dubins_plan(simulation, {3.0, 0.0, 0.0});
  auto recorder = std::make_shared<BaseRecorder>();
  auto execution = std::make_unique<execution::BaseExecution>(plan, settings_for(*plan), recorder);
  const auto id = execution->id();
  simulation.start_base_execution(std::move(execution));
  EXPECT_THROW(simulation.apply(sim::BaseVelocityCommand{{0.1, 0.0}, 1.0}), Error);  // busy
  test::run(simulation, 1.5);
  EXPECT_FALSE(simulation.cancel_base_execution(execution::next_execution_id()));
  EXPECT_TRUE(simulation.cancel_base_execution(id));
  run_until_done(
      simulation, [&] { return recorder->outcome.has_value(); }, 10.0);
  ASSERT_TRUE(recorder->outcome);
  EXPECT_EQ(recorder->outcome->status, execution::ExecutionStatus::canceled);
  const auto state = test::snapshot(simulation);
  EXPECT_LT(std::abs(state.base_twist.v), 0.02);
  EXPECT_GT(state.base_pose.x, 0.1);
  EXPECT_LT(state.base_pose.x, 2.5);
}

TEST(BaseExecution, StoppingOutsideTheTolerancesFails) {
  // The waypoint controller (the thesis's) stops within 3 cm of the path's end: asked for 1 mm,
  // it must not report success.
  sim::Simulation simulation(test::scene());
  const auto plan = dubins_plan(simulation, {1.0, 0.3, 0.3});
  auto settings = settings_for(*plan);
  settings.controller = BaseController::waypoint;
  settings.position_tolerance = 0.001;
  auto recorder = std::make_shared<BaseRecorder>();
  simulation.start_base_execution(
      std::make_unique<execution::BaseExecution>(plan, settings, recorder));
  run_until_done(
      simulation, [&] { return recorder->outcome.has_value(); }, 60.0);
  ASSERT_TRUE(recorder->outcome);
  const auto& o = *recorder->outcome;
  EXPECT_GT(o.position_error, 0.001);
  EXPECT_EQ(o.status, execution::ExecutionStatus::failed);
  EXPECT_NE(o.error.find("outside the tolerances"), std::string::npos) << o.error;
}
