#include "execution/base_execution.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "execution/contacts.hpp"

namespace porthos::execution {

using planning::Pose2D;
using planning::Twist2D;
using planning::wrap_angle;

namespace {

constexpr double kSamplePeriod = 0.05;   // s between trace samples
constexpr double kProgressPeriod = 0.1;  // s between progress reports
constexpr double kStoppedV = 0.01;       // m/s: the base counts as stopped below these
constexpr double kStoppedOmega = 0.02;   // rad/s
constexpr int kMaxCorrections = 3;
constexpr double kPivotRate = 0.002;  // per step: a time constant of a second at 2 ms

const char* phase_name(int phase) {
  static const char* names[] = {"following", "correcting", "stopping", "done"};
  return names[phase];
}

}  // namespace

BaseExecution::BaseExecution(std::shared_ptr<const planning::BasePlanResult> plan,
                             BaseExecutionSettings settings,
                             std::shared_ptr<BaseExecutionListener> listener)
    : plan_(std::move(plan)), settings_(settings), listener_(std::move(listener)) {
  if (settings_.controller == BaseController::waypoint) {
    std::vector<Pose2D> waypoints(plan_->path.begin() + (plan_->path.empty() ? 0 : 1),
                                  plan_->path.end());
    auto gains = settings_.waypoint;
    gains.max_v = std::min(gains.max_v, settings_.max_v);
    gains.max_omega = std::min(gains.max_omega, settings_.max_omega);
    follower_.emplace(std::move(waypoints), settings_.goal.theta, gains);
  }
}

void BaseExecution::abort(const std::string& reason) {
  if (abort_reason_.empty()) abort_reason_ = reason;
}

void BaseExecution::abort_now(const std::string& reason) {
  if (phase_ == Phase::done) return;
  finish(ExecutionStatus::failed, reason, last_pose_);
}

void BaseExecution::start_correction() {
  control::StabilizerGains gains;
  gains.position_tolerance = 0.6 * settings_.position_tolerance;
  gains.yaw_tolerance = 0.5 * settings_.yaw_tolerance;
  gains.max_v = std::min(gains.max_v, settings_.max_v);
  gains.max_omega = std::min(gains.max_omega, settings_.max_omega);
  parking_.emplace(settings_.goal, gains);
  ++corrections_;
  phase_ = Phase::correcting;
}

// A skid-steer base turning at omega slides sideways at -pivot * omega at base_link.
void BaseExecution::learn_pivot(const mjData& data, const model::RobotLayout& layout,
                                double heading) {
  const int dof = layout.base_dof_adr();
  const double vx = data.qvel[dof];
  const double vy = data.qvel[dof + 1];
  const double lateral = -std::sin(heading) * vx + std::cos(heading) * vy;
  const double omega = control::base_twist(data, layout).omega;  // qvel's angular part is local
  if (std::abs(omega) < 0.2) return;
  const double sample = std::clamp(-lateral / omega, -0.2, 0.2);
  pivot_ += kPivotRate * (sample - pivot_);
}

Twist2D BaseExecution::follow(const Pose2D& pose, double t, Pose2D& desired) {
  if (settings_.controller == BaseController::waypoint) {
    const Twist2D command = follower_->update(pose);
    desired = follower_->target();
    if (follower_->done()) {
      phase_ = Phase::stopping;
      stop_status_ = ExecutionStatus::succeeded;
    }
    return command;
  }
  const auto& trajectory = plan_->trajectory;
  if (t >= trajectory.duration()) {
    start_correction();
    desired = settings_.goal;
    return parking_->update(pose, pivot_);
  }
  desired = trajectory.pose_at(t);
  return control::kanayama(pose, desired, trajectory.twist_at(t), settings_.tracking);
}

void BaseExecution::measure_cross_track(const Pose2D& pose) {
  const double d = planning::distance_to_path(plan_->dense, pose.x, pose.y, hint_);
  path_index_->store(hint_);
  max_cross_track_ = std::max(max_cross_track_, d);
  sum_squared_cross_track_ += d * d;
  ++cross_track_samples_;
}

// Cancel, abort and the timeout all brake first; the status says why.
void BaseExecution::check_stop_requests(double t) {
  if (phase_ == Phase::stopping) return;
  if (cancel_requested_) {
    phase_ = Phase::stopping;
    stop_status_ = ExecutionStatus::canceled;
  } else if (!abort_reason_.empty()) {
    phase_ = Phase::stopping;
    stop_status_ = ExecutionStatus::failed;
  } else if (t > settings_.timeout) {
    abort_reason_ =
        "the base did not reach the goal within " + std::to_string(settings_.timeout) + " s";
    phase_ = Phase::stopping;
    stop_status_ = ExecutionStatus::failed;
  }
}

bool BaseExecution::stop(control::BaseController& base, const Pose2D& pose) {
  base.stop("execution");
  const auto& twist = base.measured();
  const auto& reference = base.state().reference;
  const bool stopped = std::abs(twist.v) < kStoppedV && std::abs(twist.omega) < kStoppedOmega &&
                       reference.v == 0.0 && reference.omega == 0.0;
  if (!stopped) return false;
  const double position_error = std::hypot(pose.x - settings_.goal.x, pose.y - settings_.goal.y);
  const double yaw_error = std::abs(wrap_angle(pose.theta - settings_.goal.theta));
  const bool off_goal =
      position_error > settings_.position_tolerance || yaw_error > settings_.yaw_tolerance;
  if (stop_status_ == ExecutionStatus::succeeded &&
      settings_.controller == BaseController::smooth && off_goal &&
      corrections_ < kMaxCorrections) {
    start_correction();  // braking drifted it off: once more
    return false;
  }
  if (stop_status_ == ExecutionStatus::succeeded && off_goal) {
    // Success promises the goal within the tolerances, whatever the controller did.
    std::ostringstream why;
    why << "the base stopped " << position_error << " m and " << yaw_error
        << " rad from the goal, outside the tolerances (" << settings_.position_tolerance << " m, "
        << settings_.yaw_tolerance << " rad)";
    if (settings_.controller == BaseController::smooth) {
      why << " after " << corrections_ << " corrections";
    }
    stop_status_ = ExecutionStatus::failed;
    abort_reason_ = why.str();
  }
  const bool canceled = abort_reason_.empty() && stop_status_ == ExecutionStatus::canceled;
  finish(stop_status_, canceled ? "canceled" : abort_reason_, pose);
  return true;
}

void BaseExecution::report(const mjModel& model, double t, const Pose2D& desired,
                           const Pose2D& pose) {
  if (!listener_) return;
  if (t - last_sample_ >= kSamplePeriod - 1e-9) {
    listener_->sample(t, desired, pose);
    last_sample_ = t;
  }
  if (std::fmod(t, kProgressPeriod) >= model.opt.timestep) return;
  const double duration = plan_->trajectory.duration();
  double fraction = 1.0;
  if (phase_ == Phase::following) {
    fraction = settings_.controller == BaseController::waypoint
                   ? static_cast<double>(follower_->waypoint()) /
                         std::max<std::size_t>(1, follower_->waypoints())
                   : (duration > 0.0 ? std::min(1.0, t / duration) : 1.0);
  }
  listener_->progress({fraction, planning::distance_to_path(plan_->dense, pose.x, pose.y, hint_),
                       phase_name(static_cast<int>(phase_))});
}

bool BaseExecution::update(const mjModel& model, const mjData& data,
                           const model::RobotLayout& layout, control::BaseController& base) {
  if (phase_ == Phase::done) return false;
  const int robot = model.body_rootid[layout.base_body()];
  record_contacts(
      model, data, robot, [&](int body) { return model.body_rootid[body] == robot; }, true,
      contacts_);
  now_ = data.time;
  if (start_time_ < 0.0) {
    start_time_ = now_;
    if (listener_) listener_->started(now_);
  }
  const double t = now_ - start_time_;
  const mjtNum* q = data.qpos + layout.base_qpos_adr();
  const Pose2D pose{q[0], q[1], control::base_heading(data, layout)};
  last_pose_ = pose;
  learn_pivot(data, layout, pose.theta);
  if (phase_ == Phase::following) measure_cross_track(pose);
  check_stop_requests(t);

  Pose2D desired = pose;
  Twist2D command;
  if (phase_ == Phase::following) {
    command = follow(pose, t, desired);
  } else if (phase_ == Phase::correcting) {
    command = parking_->update(pose, pivot_);
    desired = settings_.goal;
    if (parking_->done()) {
      phase_ = Phase::stopping;
      stop_status_ = ExecutionStatus::succeeded;
    }
  }
  if (phase_ == Phase::stopping) {
    if (stop(base, pose)) return false;
  } else {
    command.v = std::clamp(command.v, -settings_.max_v, settings_.max_v);
    command.omega = std::clamp(command.omega, -settings_.max_omega, settings_.max_omega);
    base.command(command, 0.1, now_);
  }
  report(model, t, desired, pose);
  return true;
}

void BaseExecution::finish(ExecutionStatus status, const std::string& error, const Pose2D& pose) {
  phase_ = Phase::done;
  BaseExecutionOutcome outcome;
  outcome.status = status;
  outcome.error = status == ExecutionStatus::succeeded ? "" : error;
  outcome.started_at = std::max(start_time_, 0.0);
  outcome.duration = start_time_ >= 0.0 ? now_ - start_time_ : 0.0;
  outcome.trajectory_duration = plan_->trajectory.duration();
  outcome.final_pose = pose;
  outcome.position_error = std::hypot(pose.x - settings_.goal.x, pose.y - settings_.goal.y);
  outcome.yaw_error = std::abs(wrap_angle(pose.theta - settings_.goal.theta));
  outcome.max_cross_track_error = max_cross_track_;
  outcome.rms_cross_track_error =
      cross_track_samples_ ? std::sqrt(sum_squared_cross_track_ / cross_track_samples_) : 0.0;
  outcome.contacts = contacts_;
  if (listener_) listener_->finished(outcome);
}

}  // namespace porthos::execution
