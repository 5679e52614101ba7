#include "motion/arm_execution.hpp"

#include <algorithm>
#include <cmath>

namespace porthos::motion {

namespace {
constexpr int kTraceEvery = 10;  // steps: 50 Hz at dt = 2 ms
}

ArmExecution::ArmExecution(planning::Trajectory trajectory, std::vector<std::size_t> joints,
                           std::shared_ptr<ExecutionListener> listener)
    : trajectory_(std::move(trajectory)), joints_(std::move(joints)),
      listener_(std::move(listener)) {}

void ArmExecution::finish(ExecutionOutcome::Status status, const std::string& error) {
  phase_ = Phase::done;
  ExecutionOutcome outcome;
  outcome.status = status;
  outcome.error = error;
  outcome.duration = start_time_ >= 0.0 ? now_ - start_time_ : 0.0;
  outcome.trajectory_duration = trajectory_.duration();
  outcome.goal_error = goal_error_;
  outcome.max_tracking_error = max_error_;
  outcome.rms_tracking_error =
      error_samples_ > 0 ? std::sqrt(sum_squared_error_ / error_samples_) : 0.0;
  outcome.contacts = contacts_;
  if (listener_) listener_->finished(outcome);
}

void ArmExecution::abort(const std::string& reason) {
  if (phase_ != Phase::done) finish(ExecutionOutcome::Status::failed, reason);
}

void ArmExecution::record_contacts(const mjModel& model, const mjData& data,
                                   const sim::RobotLayout& layout) {
  const int root = model.body_rootid[layout.base_body()];
  const int arm_root = model.jnt_bodyid[layout.joints().front().joint_id];  // link1
  const auto moves_with_arm = [&](int body) {
    for (int b = body; b > 0; b = model.body_parentid[b]) {
      if (b == arm_root) return true;
    }
    return false;
  };
  for (int i = 0; i < data.ncon; ++i) {
    const int a = model.geom_bodyid[data.contact[i].geom1];
    const int b = model.geom_bodyid[data.contact[i].geom2];
    const bool a_arm = moves_with_arm(a);
    const bool b_arm = moves_with_arm(b);
    if (a_arm == b_arm) continue;
    const int other = a_arm ? b : a;
    if (model.body_rootid[other] == root && other != 0) continue;  // the robot itself
    const std::string pair = std::string(mj_id2name(&model, mjOBJ_BODY, a_arm ? a : b)) + "/" +
                             (other == 0 ? "world" : mj_id2name(&model, mjOBJ_BODY, other));
    if (std::find(contacts_.begin(), contacts_.end(), pair) == contacts_.end()) {
      contacts_.push_back(pair);
    }
  }
}

bool ArmExecution::update(const mjModel& model, control::ArmController& arm, const mjData& data,
                          const sim::RobotLayout& layout) {
  if (phase_ == Phase::done) return false;
  record_contacts(model, data, layout);
  now_ = data.time;
  if (start_time_ < 0.0) {
    start_time_ = data.time;
    if (listener_) listener_->started(data.time);
  }
  const double t = data.time - start_time_;
  const auto actual = [&](std::size_t k) {
    return data.qpos[layout.joints()[joints_[k]].qpos_adr];
  };

  if (cancel_requested_ && (phase_ == Phase::following || phase_ == Phase::settling)) {
    // Brake every joint from its current reference at its acceleration limit.
    for (std::size_t k = 0; k < joints_.size(); ++k) {
      const auto& info = layout.joints()[joints_[k]];
      const auto& ref = arm.reference(joints_[k]);
      const double stop = ref.position + ref.velocity * std::abs(ref.velocity) /
                                             (2.0 * info.acceleration);
      arm.set_goal(joints_[k], stop);
    }
    phase_ = Phase::stopping;
  }

  switch (phase_) {
    case Phase::following: {
      trajectory_.sample(t, q_, qd_, qdd_);
      double error = 0.0;
      for (std::size_t k = 0; k < joints_.size(); ++k) {
        arm.set_reference(joints_[k], {q_[k], qd_[k], qdd_[k]});
        const double e = std::abs(actual(k) - arm.reference(joints_[k]).position);
        error = std::max(error, e);
        sum_squared_error_ += e * e;
        ++error_samples_;
      }
      max_error_ = std::max(max_error_, error);
      if (steps_ % kTraceEvery == 0 && listener_) {
        std::vector<double> now(joints_.size());
        for (std::size_t k = 0; k < joints_.size(); ++k) now[k] = actual(k);
        listener_->sample(t, q_, now);
        listener_->progress(std::min(1.0, t / std::max(trajectory_.duration(), 1e-9)), error);
      }
      if (t >= trajectory_.duration()) {
        for (std::size_t k = 0; k < joints_.size(); ++k) {
          arm.set_goal(joints_[k], trajectory_.positions.back()[k]);
        }
        phase_ = Phase::settling;
        settle_start_ = t;
      }
      break;
    }
    case Phase::settling: {
      goal_error_ = 0.0;
      for (std::size_t k = 0; k < joints_.size(); ++k) {
        goal_error_ = std::max(goal_error_, std::abs(actual(k) - trajectory_.positions.back()[k]));
      }
      if (steps_ % kTraceEvery == 0 && listener_) {
        std::vector<double> now(joints_.size());
        for (std::size_t k = 0; k < joints_.size(); ++k) now[k] = actual(k);
        listener_->sample(t, trajectory_.positions.back(), now);
        listener_->progress(1.0, goal_error_);
      }
      if (goal_error_ <= kSettleTolerance) {
        finish(ExecutionOutcome::Status::succeeded, "");
      } else if (t - settle_start_ > kSettleTimeout) {
        if (goal_error_ <= kGoalTolerance) {
          finish(ExecutionOutcome::Status::succeeded, "");
        } else {
          finish(ExecutionOutcome::Status::failed,
                 "the arm did not reach the goal within tolerance (error " +
                     std::to_string(goal_error_) + " rad)");
        }
      }
      break;
    }
    case Phase::stopping: {
      bool stopped = true;
      for (std::size_t k = 0; k < joints_.size(); ++k) stopped = stopped && arm.at_goal(joints_[k]);
      if (stopped) finish(ExecutionOutcome::Status::canceled, "canceled");
      break;
    }
    case Phase::done: break;
  }
  ++steps_;
  return phase_ != Phase::done;
}

}  // namespace porthos::motion
