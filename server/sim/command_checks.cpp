#include "sim/command_checks.hpp"

#include <cmath>
#include <sstream>

#include "porthos/api/error.hpp"

namespace porthos::sim {

namespace {

std::string format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

void check_command(const Scene& scene, const api::BaseVelocityRequest& request) {
  const auto& limits = scene.robot.drive_limits();
  if (std::abs(request.v) > limits.max_v) {
    throw api::unprocessable("v = " + format(request.v) + " m/s exceeds the limit of +/-" +
                                 format(limits.max_v) + " m/s",
                             "out_of_range");
  }
  if (std::abs(request.omega) > limits.max_omega) {
    throw api::unprocessable("omega = " + format(request.omega) +
                                 " rad/s exceeds the limit of +/-" + format(limits.max_omega) +
                                 " rad/s",
                             "out_of_range");
  }
  if (request.duration && *request.duration > kMaxBaseCommandDuration) {
    throw api::unprocessable("duration must be <= " + format(kMaxBaseCommandDuration) + " s",
                             "out_of_range");
  }
}

void check_command(const Scene& scene, const api::ArmJointsRequest& request) {
  for (const auto& [name, position] : request.positions) {
    const ControlledJoint* joint = scene.robot.find_joint(name);
    if (joint == nullptr || joint->group != JointGroup::arm) {
      throw api::unprocessable("unknown arm joint '" + name + "'", "unknown_joint");
    }
    if (position < joint->lower || position > joint->upper) {
      throw api::unprocessable("joint '" + name + "' target " + format(position) +
                                   " is outside its limits [" + format(joint->lower) + ", " +
                                   format(joint->upper) + "]",
                               "out_of_range");
    }
  }
}

void check_command(const Scene& scene, const api::GripperRequest& request) {
  if (request.kind != api::GripperRequest::Kind::opening) return;
  const double max_opening = scene.robot.max_gripper_opening();
  if (request.opening < 0.0 || request.opening > max_opening + 1e-12) {
    throw api::unprocessable("opening must be in [0, " + format(max_opening) + "] m",
                             "out_of_range");
  }
}

void check_command(const Scene& scene, const api::ResetRequest& request) {
  if (request.keyframe && find_keyframe(*scene.model, *request.keyframe) < 0) {
    throw api::unprocessable("scene has no keyframe '" + *request.keyframe + "'",
                             "unknown_keyframe");
  }
}

void check_command(const Scene&, const api::RateRequest& request) {
  if (request.rtf && (*request.rtf <= 0.0 || *request.rtf > kMaxRealTimeFactor)) {
    throw api::unprocessable("rtf must be in (0, " + format(kMaxRealTimeFactor) + "] or \"max\"",
                             "out_of_range");
  }
}

void check_command(const Scene&, const api::StepRequest& request) {
  if (request.steps < 1 || request.steps > kMaxStepsPerRequest) {
    throw api::unprocessable("steps must be in [1, " + std::to_string(kMaxStepsPerRequest) + "]",
                             "out_of_range");
  }
}

}  // namespace porthos::sim
