#pragma once
// The simulated robot and world: one mjData, stepped at the model's fixed timestep with the
// controllers running between mj_step1 and mj_step2 of every step.
//
// Thread ownership: a Simulation and its mjData belong to exactly one thread (the SimLoop's
// thread in the server, the test's thread in unit tests). Nothing here is synchronised.
// Given the same scene and the same calls, it produces bit-identical states.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/arm_controller.hpp"
#include "control/base_controller.hpp"
#include "control/grip.hpp"
#include "control/odometry.hpp"
#include "execution/arm_execution.hpp"
#include "execution/base_execution.hpp"
#include "model/mujoco_ptr.hpp"
#include "model/scene.hpp"
#include "sim/commands.hpp"
#include "sim/divergence_guard.hpp"
#include "sim/events.hpp"
#include "sim/snapshot.hpp"

namespace porthos::sim {

class Simulation {
 public:
  explicit Simulation(model::ScenePtr scene);
  // A simulation of `scene` (a rebuilt model of the same world) continuing `previous`: joints
  // with the same name keep their positions and velocities, `placed` gives new ones theirs;
  // time, step count, odometry and the arm's goals carry over.
  static std::unique_ptr<Simulation> continuing(
      model::ScenePtr scene, const Simulation& previous,
      const std::map<std::string, std::vector<double>>& placed);

  const model::Scene& scene() const { return *scene_; }
  const model::ScenePtr& scene_ptr() const { return scene_; }
  const mjData& data() const { return *data_; }
  std::uint64_t step_count() const { return steps_; }
  double time() const { return data_->time; }
  double timestep() const { return scene_->model->opt.timestep; }

  void step();
  // To `keyframe` ("home" by default when the scene has one, else the model's qpos0). Controllers
  // restart with it: setpoints at the new positions, integrators cleared, base stopped.
  void reset(const std::optional<std::string>& keyframe = std::nullopt);

  // Places the robot instantly (no dynamics): the base at `base` (on the floor) and the named
  // joints at their values; velocities zeroed and controllers restarted to hold the new pose.
  void teleport(const std::optional<planning::Pose2D>& base,
                const std::map<std::string, double>& joints);

  // Commands, already checked against the limits (sim/command_checks.hpp). Driving the base or
  // the arm while a plan executes on it throws Error base_busy / arm_busy.
  void apply(const BaseVelocityCommand& command);
  void apply(const ArmTargetsCommand& command);
  void apply(const GripperCommand& command);
  void apply(const ControlSettings& settings);

  // Trajectory execution on the arm (one at a time; Error arm_busy when one is running).
  void start_arm_execution(std::unique_ptr<execution::ArmExecution> execution);
  // Cancel and abort reach only the execution `which` names, so a late request cannot stop the
  // next one; nullopt: whichever runs. False when it is not running.
  bool cancel_arm_execution(std::optional<execution::ExecutionId> which = std::nullopt);
  bool arm_executing() const { return arm_execution_ != nullptr; }

  // Base plan execution (one at a time; Error base_busy when one is running). A base execution
  // survives a rebuilt world: the SimLoop moves it into the continuing Simulation.
  void start_base_execution(std::unique_ptr<execution::BaseExecution> execution);
  bool cancel_base_execution(std::optional<execution::ExecutionId> which = std::nullopt);
  bool abort_base_execution(const std::string& reason,
                            std::optional<execution::ExecutionId> which = std::nullopt);
  bool base_executing() const { return base_execution_ != nullptr; }
  // A whole-body plan's two halves, started in this step together (Error arm_busy or base_busy
  // when either execution runs): they follow one timed trajectory on the same clock.
  void start_whole_body_execution(std::unique_ptr<execution::ArmExecution> arm,
                                  std::unique_ptr<execution::BaseExecution> base);
  std::unique_ptr<execution::BaseExecution> release_base_execution() {
    return std::move(base_execution_);
  }

  control::ArmController& arm() { return arm_; }
  const control::ArmController& arm() const { return arm_; }
  control::BaseController& base() { return base_; }

  // Physical and controller state; the loop adds its pacing fields.
  void fill_snapshot(StateSnapshot& snapshot);

  const EventLog& events() const { return events_; }

 private:
  void restart_controllers();
  void fill_gripper(const mjModel& model, const mjData& data, StateSnapshot& snapshot) const;
  // A step went numerically bad: executions stop, the last good state (or the keyframe) comes
  // back at rest, and the event is logged.
  void recover(const std::string& problem, double time_before);
  // Ends the executions that run, as failed with `reason`.
  void abort_executions(const std::string& reason);

  model::ScenePtr scene_;
  model::DataPtr data_;  // owned by this Simulation's thread
  control::ArmController arm_;
  control::BaseController base_;
  control::WheelOdometry odometry_;
  control::Grip grip_;
  std::unique_ptr<execution::ArmExecution> arm_execution_;
  std::unique_ptr<execution::BaseExecution> base_execution_;
  std::uint64_t steps_ = 0;
  int instability_resets_ = 0;
  DivergenceGuard guard_;
  EventLog events_;
};

}  // namespace porthos::sim
