#include "execution/arm_execution.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "execution/contacts.hpp"

namespace porthos::execution {

namespace {
constexpr int kTraceEvery = 10;  // steps: 50 Hz at dt = 2 ms
}

ArmExecution::ArmExecution(planning::Trajectory trajectory, std::vector<std::size_t> joints,
                           std::shared_ptr<ArmExecutionListener> listener, double settle_timeout)
    : trajectory_(std::move(trajectory)),
      joints_(std::move(joints)),
      listener_(std::move(listener)),
      settle_timeout_(settle_timeout) {}

void ArmExecution::finish(ExecutionStatus status, const std::string& error) {
  phase_ = Phase::done;
  ArmExecutionOutcome outcome;
  outcome.status = status;
  outcome.error = error;
  outcome.started_at = std::max(start_time_, 0.0);
  outcome.duration = start_time_ >= 0.0 ? now_ - start_time_ : 0.0;
  outcome.trajectory_duration = trajectory_.duration();
  outcome.goal_error = goal_error_;
  outcome.goal_reached = goal_reached_;
  outcome.max_tracking_error = max_error_;
  outcome.rms_tracking_error =
      error_samples_ > 0 ? std::sqrt(sum_squared_error_ / error_samples_) : 0.0;
  outcome.contacts = contacts_;
  if (listener_) listener_->finished(outcome);
}

void ArmExecution::abort(const std::string& reason) {
  if (phase_ != Phase::done) finish(ExecutionStatus::failed, reason);
}

std::vector<double> ArmExecution::actual(const mjData& data,
                                         const model::RobotLayout& layout) const {
  std::vector<double> out(joints_.size());
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    out[k] = data.qpos[layout.joints()[joints_[k]].qpos_adr];
  }
  return out;
}

// Holds every joint where its reference comes to rest at its acceleration limit.
void ArmExecution::hold(control::ArmController& arm, const model::RobotLayout& layout) {
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    const auto& info = layout.joints()[joints_[k]];
    const auto& ref = arm.reference(joints_[k]);
    const double stop =
        ref.position + ref.velocity * std::abs(ref.velocity) / (2.0 * info.acceleration);
    arm.set_goal(joints_[k], stop);
  }
  phase_ = Phase::stopping;
}

double ArmExecution::braking_time(const model::RobotLayout& layout, double t) {
  // Slowing time linearly to 0 over T asks each joint for |qd(s)| / T on top of the path's own
  // acceleration; T covers the fastest joint over the stretch braking passes (s goes T/2 on).
  double time = 0.0;
  for (int round = 0; round < 3; ++round) {
    double needed = 0.0;
    for (double s = t; s <= t + 0.5 * time + 1e-9; s += 0.01) {
      trajectory_.sample(s, q_, qd_, qdd_);
      for (std::size_t k = 0; k < joints_.size(); ++k) {
        needed = std::max(needed, std::abs(qd_[k]) / layout.joints()[joints_[k]].acceleration);
      }
    }
    if (needed <= time) break;
    time = needed;
  }
  return time;
}

void ArmExecution::start_braking(control::ArmController& arm, const model::RobotLayout& layout,
                                 double t) {
  brake_start_ = t;
  brake_from_ = std::min(t, trajectory_.duration());
  brake_time_ = braking_time(layout, brake_from_);
  phase_ = Phase::braking;
  if (brake_time_ <= 0.0) hold(arm, layout);
}

// The trajectory's time runs at rate sigma = 1 - tau / T, so the reference stays on the path:
// q(s), qd(s) sigma, qdd(s) sigma^2 - qd(s) / T.
void ArmExecution::brake_along_path(control::ArmController& arm, const mjData& data,
                                    const model::RobotLayout& layout, double t) {
  const double tau = std::min(t - brake_start_, brake_time_);
  const double sigma = 1.0 - tau / brake_time_;
  const double s = brake_from_ + tau - tau * tau / (2.0 * brake_time_);
  trajectory_.sample(s, q_, qd_, qdd_);
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    arm.set_reference(joints_[k],
                      {q_[k], qd_[k] * sigma, qdd_[k] * sigma * sigma - qd_[k] / brake_time_});
  }
  if (steps_ % kTraceEvery == 0 && listener_) listener_->sample(t, q_, actual(data, layout));
  if (tau >= brake_time_) {
    for (std::size_t k = 0; k < joints_.size(); ++k) arm.set_goal(joints_[k], q_[k]);
    phase_ = Phase::stopping;
  }
}

void ArmExecution::follow(control::ArmController& arm, const mjData& data,
                          const model::RobotLayout& layout, double t) {
  trajectory_.sample(t, q_, qd_, qdd_);
  const auto now = actual(data, layout);
  double error = 0.0;
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    arm.set_reference(joints_[k], {q_[k], qd_[k], qdd_[k]});
    const double e = std::abs(now[k] - arm.reference(joints_[k]).position);
    error = std::max(error, e);
    sum_squared_error_ += e * e;
    ++error_samples_;
  }
  max_error_ = std::max(max_error_, error);
  if (steps_ % kTraceEvery == 0 && listener_) {
    listener_->sample(t, q_, now);
    listener_->progress({std::min(1.0, t / std::max(trajectory_.duration(), 1e-9)), error});
  }
  if (t >= trajectory_.duration()) {
    for (std::size_t k = 0; k < joints_.size(); ++k) {
      arm.set_goal(joints_[k], trajectory_.positions.back()[k]);
    }
    phase_ = Phase::settling;
    settle_start_ = t;
  }
}

double ArmExecution::error_to_goal(const std::vector<double>& now) const {
  double error = 0.0;
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    error = std::max(error, std::abs(now[k] - trajectory_.positions.back()[k]));
  }
  return error;
}

void ArmExecution::settle(const mjData& data, const model::RobotLayout& layout, double t) {
  const auto now = actual(data, layout);
  goal_error_ = error_to_goal(now);
  double speed = 0.0;
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    speed = std::max(speed, std::abs(data.qvel[layout.joints()[joints_[k]].dof_adr]));
  }
  if (steps_ % kTraceEvery == 0 && listener_) {
    listener_->sample(t, trajectory_.positions.back(), now);
    listener_->progress({1.0, goal_error_});
  }
  if (goal_error_ <= kSettleTolerance && speed <= kSettleVelocity) {
    if (settled_since_ < 0.0) settled_since_ = t;
    if (t - settled_since_ >= kSettleTime) {
      goal_reached_ = true;
      finish(ExecutionStatus::succeeded, "");
    }
    return;
  }
  settled_since_ = -1.0;
  if (t - settle_start_ > settle_timeout_) {
    std::ostringstream why;
    why << "the arm did not settle within " << kSettleTolerance << " rad of the goal in "
        << settle_timeout_ << " s (error " << goal_error_ << " rad, moving at " << speed
        << " rad/s)";
    finish(ExecutionStatus::failed, why.str());
  }
}

bool ArmExecution::update(const mjModel& model, control::ArmController& arm, const mjData& data,
                          const model::RobotLayout& layout) {
  if (phase_ == Phase::done) return false;
  const int arm_root = model.jnt_bodyid[layout.joints().front().joint_id];  // link1
  record_contacts(
      model, data, model.body_rootid[layout.base_body()],
      [&](int body) {
        for (int b = body; b > 0; b = model.body_parentid[b]) {
          if (b == arm_root) return true;
        }
        return false;
      },
      false, contacts_);
  now_ = data.time;
  if (start_time_ < 0.0) {
    start_time_ = data.time;
    if (listener_) listener_->started(data.time);
  }
  const double t = data.time - start_time_;
  if (cancel_requested_ && phase_ == Phase::following) start_braking(arm, layout, t);
  if (cancel_requested_ && phase_ == Phase::settling) hold(arm, layout);
  switch (phase_) {
    case Phase::following:
      follow(arm, data, layout, t);
      break;
    case Phase::braking:
      brake_along_path(arm, data, layout, t);
      break;
    case Phase::settling:
      settle(data, layout, t);
      break;
    case Phase::stopping: {
      bool stopped = true;
      for (std::size_t k = 0; k < joints_.size(); ++k) stopped = stopped && arm.at_goal(joints_[k]);
      goal_error_ = error_to_goal(actual(data, layout));  // where it stopped, short of the goal
      if (stopped) finish(ExecutionStatus::canceled, "canceled");
      break;
    }
    case Phase::done:
      break;
  }
  ++steps_;
  return phase_ != Phase::done;
}

}  // namespace porthos::execution
