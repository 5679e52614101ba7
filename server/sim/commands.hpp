#pragma once
// The commands the simulation takes, in its own terms (the API's requests are converted to these in
// routes/). Checked against the robot's limits by sim/command_checks before they are queued.

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "porthos/common/names.hpp"
#include "porthos/planning/diff_drive.hpp"

namespace porthos::sim {

// Drive the base at a body twist.
struct BaseVelocityCommand {
  planning::Twist2D twist;         // m/s forward, rad/s counter-clockwise
  std::optional<double> duration;  // s of simulated time; without it the watchdog applies
};

// Hold targets for arm joints, reached on the setpoint's trapezoidal profile.
struct ArmTargetsCommand {
  std::map<std::string, double> positions;  // joint name -> target (rad)
  std::optional<double> velocity_scale;     // fraction of each joint's velocity limit, (0, 1]
};

// The distance between the fingers to move to (0 closes, the maximum opens). Closing, a finger
// that touches an object presses it with `force` (control/grip.hpp).
struct GripperCommand {
  double opening = 0.0;  // m
  double force = 3.0;    // N per finger, within the claws' limit
};

// Controller settings; fields left empty keep their value.
struct ControlSettings {
  std::optional<ArmMode> arm_mode;
  std::optional<bool> slip_compensation;
  std::optional<double> watchdog_timeout;  // s of simulated time
  std::optional<HeadingSource> odometry_heading;
};

// What the simulation runs, and how fast.
struct RunState {
  bool paused = false;
};
struct RateSetting {
  std::optional<double> rtf;  // empty: as fast as possible
};
struct StepReport {
  double sim_time = 0.0;
  std::uint64_t step = 0;
};

}  // namespace porthos::sim
