#pragma once
// Checks of commands against the robot's limits, run on the caller's thread before a command is
// queued, so bad input never reaches the simulation. Each throws porthos::Error (out_of_range,
// unknown_joint, unknown_keyframe) naming the value and the limit.

#include <cstdint>
#include <optional>
#include <string>

#include "model/scene.hpp"
#include "sim/commands.hpp"

namespace porthos::sim {

void check_command(const model::Scene& scene, const BaseVelocityCommand& command);
void check_command(const model::Scene& scene, const ArmTargetsCommand& command);
void check_command(const model::Scene& scene, const GripperCommand& command);
void check_control(const ControlSettings& settings);
void check_keyframe(const model::Scene& scene, const std::optional<std::string>& keyframe);
void check_rate(const RateSetting& rate);
void check_steps(std::int64_t steps);

// "unknown arm joint 'elbow' (arm joints: shoulder_base, ..., wrist_pitch)", for messages.
std::string unknown_arm_joint(const model::RobotLayout& robot, const std::string& name);

constexpr double kMaxBaseCommandDuration = 3600.0;  // s
// One step request holds the simulation thread for at most this many steps (100 s of simulated
// time, about a second of wall time), and at most kMaxPendingSteps wait: more is 429.
constexpr std::int64_t kMaxStepsPerRequest = 50000;
constexpr std::int64_t kMaxPendingSteps = 100000;
constexpr double kMaxRealTimeFactor = 1000.0;
constexpr double kMaxWatchdogTimeout = 60.0;  // s
constexpr double kMinGripForce = 0.5;         // N per finger: less lets a grasped object slip

}  // namespace porthos::sim
