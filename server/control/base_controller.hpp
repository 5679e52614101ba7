#pragma once
// Differential-drive control of the skid-steer P3-AT. A (v, omega) command, ramped within the
// acceleration limits, is mapped to left/right wheel speeds by the thesis kinematics and tracked
// by one velocity PI per wheel. A skid-steer base turns less than the unicycle model predicts
// (its wheels slide sideways), so an adaptive slip factor, learned from the yaw-rate gyro and the
// base's forward speed, scales the wheel command until the measured twist matches the command.
// A command expires after its duration, or after the watchdog timeout when it has none.

#include <array>
#include <optional>
#include <string>

#include <mujoco/mujoco.h>

#include "control/pid.hpp"
#include "model/robot_layout.hpp"
#include "porthos/planning/diff_drive.hpp"

namespace porthos::control {

struct BaseCommandState {
  planning::Twist2D commanded;  // the last accepted command (zero once expired)
  planning::Twist2D reference;  // ramped reference being tracked
  double expires_at = 0.0;      // sim time at which the command stops the base
  bool has_duration = false;    // expiry from the command's duration, not the watchdog
  bool active = false;          // a nonzero command is in force
  std::string last_stop;        // "", "watchdog", "duration", "stop", "reset"
};

class BaseController {
 public:
  explicit BaseController(const model::RobotLayout& layout);

  void reset();
  // The caller validates the command against the limits. now = sim time.
  void command(const planning::Twist2D& twist, std::optional<double> duration, double now);
  void stop(const std::string& reason);

  void set_watchdog_timeout(double seconds) { watchdog_timeout_ = seconds; }
  double watchdog_timeout() const { return watchdog_timeout_; }
  void set_slip_compensation(bool enabled);
  bool slip_compensation() const { return slip_compensation_; }

  // Call after mj_step1 (needs the gyro reading); writes the wheel actuators' ctrl.
  void update(const mjModel& model, mjData& data);

  const BaseCommandState& state() const { return state_; }
  // Measured body twist (forward speed, yaw rate) at the last update.
  const planning::Twist2D& measured() const { return measured_; }
  double slip_factor_v() const { return slip_v_; }
  double slip_factor_omega() const { return slip_omega_; }

 private:
  void adapt_slip(double dt);

  const model::RobotLayout& layout_;
  BaseCommandState state_;
  planning::Twist2D measured_;
  std::array<Pid, 4> wheel_pids_;
  double watchdog_timeout_ = 0.5;
  bool slip_compensation_ = true;
  double slip_v_ = 1.0;      // wheel speed multiplier for v
  double slip_omega_ = 1.0;  // wheel speed multiplier for omega
};

// The base's heading (yaw) and its forward speed / yaw rate, from the free joint.
double base_heading(const mjData& data, const model::RobotLayout& layout);
planning::Twist2D base_twist(const mjData& data, const model::RobotLayout& layout);

}  // namespace porthos::control
