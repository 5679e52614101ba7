#include "control/base_controller.hpp"

#include <algorithm>
#include <cmath>

namespace porthos::control {

namespace {

constexpr double kWheelP = 3.0;         // N*m per rad/s
constexpr double kWheelI = 30.0;        // N*m per rad
constexpr double kSlipRate = 3.0;       // 1/s: the slip factors converge in about 1/3 s
constexpr double kSlipMinSpeed = 0.05;  // m/s or rad/s below which slip is not learned

// A <velocity> actuator (affine bias -kv * qvel) takes the wheel speed itself as its control.
bool velocity_servo(const mjModel& model, int actuator) {
  return model.actuator_biastype[actuator] == mjBIAS_AFFINE &&
         model.actuator_biasprm[mjNBIAS * actuator + 2] < 0.0;
}

double ramp(double current, double target, double max_step) {
  return current + std::clamp(target - current, -max_step, max_step);
}

}  // namespace

double base_heading(const mjData& data, const model::RobotLayout& layout) {
  const mjtNum* q = data.qpos + layout.base_qpos_adr() + 3;  // w x y z
  return std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
}

planning::Twist2D base_twist(const mjData& data, const model::RobotLayout& layout) {
  const double theta = base_heading(data, layout);
  const mjtNum* qvel = data.qvel + layout.base_dof_adr();
  // Free joint: linear velocity in the world frame, angular velocity in the body frame.
  mjtNum local_angular[3] = {qvel[3], qvel[4], qvel[5]};
  mjtNum world_angular[3];
  mju_rotVecMat(world_angular, local_angular, data.xmat + 9 * layout.base_body());
  return {qvel[0] * std::cos(theta) + qvel[1] * std::sin(theta), world_angular[2]};
}

BaseController::BaseController(const model::RobotLayout& layout) : layout_(layout) {
  for (std::size_t i = 0; i < wheel_pids_.size(); ++i) {
    const double limit = layout_.wheels()[i].torque_limit;
    wheel_pids_[i] = Pid({kWheelP, kWheelI, 0.0, limit}, limit, Pid::AntiWindup::clamp_conditional);
  }
}

void BaseController::reset() {
  state_ = BaseCommandState{};
  state_.last_stop = "reset";
  measured_ = {};
  for (auto& pid : wheel_pids_) pid.reset();
  slip_v_ = 1.0;
  slip_omega_ = slip_compensation_ ? layout_.drive_limits().turn_slip_factor : 1.0;
}

void BaseController::command(const planning::Twist2D& twist, std::optional<double> duration,
                             double now) {
  state_.commanded = twist;
  state_.has_duration = duration.has_value();
  state_.expires_at = now + duration.value_or(watchdog_timeout_);
  state_.active = twist.v != 0.0 || twist.omega != 0.0;
  state_.last_stop.clear();
}

void BaseController::stop(const std::string& reason) {
  state_.commanded = {};
  state_.active = false;
  state_.last_stop = reason;
}

void BaseController::set_slip_compensation(bool enabled) {
  slip_compensation_ = enabled;
  slip_v_ = 1.0;
  slip_omega_ = enabled ? layout_.drive_limits().turn_slip_factor : 1.0;
}

void BaseController::adapt_slip(double dt) {
  const auto& ref = state_.reference;
  // Multiplicative factors: zero command still means zero wheel speed, whatever was learned.
  if (std::abs(ref.omega) > kSlipMinSpeed) {
    slip_omega_ += kSlipRate * dt * (ref.omega - measured_.omega) / ref.omega;
    slip_omega_ = std::clamp(slip_omega_, 0.8, 3.0);
  }
  if (std::abs(ref.v) > kSlipMinSpeed) {
    slip_v_ += kSlipRate * dt * (ref.v - measured_.v) / ref.v;
    slip_v_ = std::clamp(slip_v_, 0.8, 1.5);
  }
}

void BaseController::update(const mjModel& model, mjData& data) {
  const double dt = model.opt.timestep;
  if (state_.active && data.time >= state_.expires_at) {
    stop(state_.has_duration ? "duration" : "watchdog");
  }
  const auto& limits = layout_.drive_limits();
  state_.reference.v = ramp(state_.reference.v, state_.commanded.v, limits.max_accel * dt);
  state_.reference.omega =
      ramp(state_.reference.omega, state_.commanded.omega, limits.max_alpha * dt);

  measured_ = {base_twist(data, layout_).v, data.sensordata[layout_.gyro_adr() + 2]};
  if (slip_compensation_) adapt_slip(dt);

  const planning::Twist2D wheel_twist{state_.reference.v * slip_v_,
                                      state_.reference.omega * slip_omega_};
  const auto target = planning::wheel_speeds_for(layout_.drive(), wheel_twist);
  for (std::size_t i = 0; i < wheel_pids_.size(); ++i) {
    const auto& wheel = layout_.wheels()[i];
    const double wanted = wheel.left ? target.left : target.right;
    if (velocity_servo(model, wheel.actuator_id)) {
      data.ctrl[wheel.actuator_id] = wanted;
      continue;
    }
    const double error = wanted - data.qvel[wheel.dof_adr];
    data.ctrl[wheel.actuator_id] = wheel_pids_[i].update(error, 0.0, dt);
  }
}

}  // namespace porthos::control
