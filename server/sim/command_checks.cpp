#include "sim/command_checks.hpp"

#include <cmath>
#include <sstream>

#include "porthos/common/error.hpp"

namespace porthos::sim {

namespace {

std::string format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

[[noreturn]] void out_of_range(const std::string& message) {
  throw Error(ErrorCode::out_of_range, message);
}

}  // namespace

void check_command(const model::Scene& scene, const BaseVelocityCommand& command) {
  const auto& limits = scene.robot.drive_limits();
  if (std::abs(command.twist.v) > limits.max_v) {
    out_of_range("v = " + format(command.twist.v) + " m/s exceeds the limit of +/-" +
                 format(limits.max_v) + " m/s");
  }
  if (std::abs(command.twist.omega) > limits.max_omega) {
    out_of_range("omega = " + format(command.twist.omega) + " rad/s exceeds the limit of +/-" +
                 format(limits.max_omega) + " rad/s");
  }
  if (command.duration &&
      (*command.duration <= 0.0 || *command.duration > kMaxBaseCommandDuration)) {
    out_of_range("duration must be in (0, " + format(kMaxBaseCommandDuration) + "] s");
  }
}

std::string unknown_arm_joint(const model::RobotLayout& robot, const std::string& name) {
  std::string known;
  for (const auto& joint : robot.joints()) {
    if (joint.group != model::JointGroup::arm) continue;
    known += (known.empty() ? "" : ", ") + joint.name;
  }
  return "unknown arm joint '" + name + "' (arm joints: " + known + ")";
}

void check_command(const model::Scene& scene, const ArmTargetsCommand& command) {
  for (const auto& [name, position] : command.positions) {
    const model::ControlledJoint* joint = scene.robot.find_joint(name);
    if (joint == nullptr || joint->group != model::JointGroup::arm) {
      throw Error(ErrorCode::unknown_joint, unknown_arm_joint(scene.robot, name));
    }
    if (position < joint->lower || position > joint->upper) {
      out_of_range("joint '" + name + "' target " + format(position) +
                   " rad is outside its limits [" + format(joint->lower) + ", " +
                   format(joint->upper) + "] rad");
    }
  }
  if (command.velocity_scale &&
      !(*command.velocity_scale > 0.0 && *command.velocity_scale <= 1.0)) {
    out_of_range("velocity_scale must be in (0, 1]");
  }
}

void check_command(const model::Scene& scene, const GripperCommand& command) {
  const double max_opening = scene.robot.max_gripper_opening();
  if (command.opening < 0.0 || command.opening > max_opening + 1e-12) {
    out_of_range("opening must be in [0, " + format(max_opening) + "] m");
  }
  const double max_force = scene.robot.joints()[scene.robot.claw_right_index()].effort;
  if (!(command.force >= kMinGripForce && command.force <= max_force)) {
    out_of_range("force must be in [" + format(kMinGripForce) + ", " + format(max_force) +
                 "] N (the claws' limit)");
  }
}

void check_control(const ControlSettings& settings) {
  if (settings.watchdog_timeout &&
      !(*settings.watchdog_timeout > 0.0 && *settings.watchdog_timeout <= kMaxWatchdogTimeout)) {
    out_of_range("watchdog_timeout must be in (0, " + format(kMaxWatchdogTimeout) + "] s");
  }
}

void check_keyframe(const model::Scene& scene, const std::optional<std::string>& keyframe) {
  if (keyframe && model::find_keyframe(*scene.model, *keyframe) < 0) {
    const mjModel& m = *scene.model;
    std::string known;
    for (int k = 0; k < m.nkey; ++k) {
      const char* name = mj_id2name(&m, mjOBJ_KEY, k);
      if (name != nullptr && *name != '\0')
        known += (known.empty() ? "" : ", ") + std::string(name);
    }
    throw Error(ErrorCode::unknown_keyframe,
                "scene has no keyframe '" + *keyframe + "' (" +
                    (known.empty() ? std::string("it has none") : "its keyframes: " + known) + ")");
  }
}

void check_rate(const RateSetting& rate) {
  if (rate.rtf && (*rate.rtf <= 0.0 || *rate.rtf > kMaxRealTimeFactor)) {
    out_of_range("rtf must be in (0, " + format(kMaxRealTimeFactor) + "] or \"max\"");
  }
}

void check_steps(std::int64_t steps) {
  if (steps < 1 || steps > kMaxStepsPerRequest) {
    out_of_range("steps must be in [1, " + std::to_string(kMaxStepsPerRequest) + "]");
  }
}

}  // namespace porthos::sim
