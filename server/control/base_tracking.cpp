#include "control/base_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace porthos::control {

using planning::Pose2D;
using planning::Twist2D;
using planning::wrap_angle;

namespace {
constexpr double kTurnAgain = 1.5708;  // rad: beyond this the waypoint is behind the robot
}  // namespace

Twist2D kanayama(const Pose2D& actual, const Pose2D& reference, const Twist2D& reference_twist,
                 const TrackingGains& gains) {
  const double dx = reference.x - actual.x;
  const double dy = reference.y - actual.y;
  const double c = std::cos(actual.theta);
  const double s = std::sin(actual.theta);
  const double e_x = c * dx + s * dy;
  const double e_y = -s * dx + c * dy;
  const double e_theta = wrap_angle(reference.theta - actual.theta);
  const double v_r = reference_twist.v;
  // The heading term scales with |v_r|: with v_r it pushes the heading away from the reference
  // whenever the path runs backwards (Reeds-Shepp), and the base spins off it. The lateral term
  // keeps v_r's sign: steering while reversing moves the base sideways the other way.
  return {v_r * std::cos(e_theta) + gains.k_x * e_x,
          reference_twist.omega + v_r * gains.k_y * e_y +
              std::abs(v_r) * gains.k_theta * std::sin(e_theta)};
}

WaypointFollower::WaypointFollower(std::vector<Pose2D> waypoints, double final_yaw,
                                   WaypointGains gains)
    : waypoints_(std::move(waypoints)), final_yaw_(final_yaw), gains_(gains) {
  if (waypoints_.empty()) phase_ = Phase::final_turn;
}

Pose2D WaypointFollower::target() const {
  if (waypoints_.empty()) return {0, 0, final_yaw_};
  const Pose2D& w = waypoints_[std::min(next_, waypoints_.size() - 1)];
  return {w.x, w.y, phase_ == Phase::final_turn || phase_ == Phase::done ? final_yaw_ : w.theta};
}

void WaypointFollower::advance() {
  ++next_;
  phase_ = next_ < waypoints_.size() ? Phase::turn : Phase::final_turn;
}

Twist2D WaypointFollower::update(const Pose2D& pose) {
  const auto clamp = [&](double v, double w) {
    return Twist2D{std::clamp(v, -gains_.max_v, gains_.max_v),
                   std::clamp(w, -gains_.max_omega, gains_.max_omega)};
  };
  // Loops only to skip phases that are already complete (at most a few passes).
  for (int pass = 0; pass < 4; ++pass) {
    if (phase_ == Phase::done) return {};
    if (phase_ == Phase::final_turn) {
      const double error = wrap_angle(final_yaw_ - pose.theta);
      if (std::abs(error) <= gains_.yaw_tolerance) {
        phase_ = Phase::done;
        continue;
      }
      return clamp(0.0, gains_.k_final * error);
    }
    const Pose2D& w = waypoints_[next_];
    const double rho = std::hypot(w.x - pose.x, w.y - pose.y);
    if (rho <= gains_.distance_tolerance) {
      advance();
      continue;
    }
    const double alpha = wrap_angle(std::atan2(w.y - pose.y, w.x - pose.x) - pose.theta);
    if (phase_ == Phase::turn) {
      if (std::abs(alpha) <= gains_.heading_tolerance) {
        phase_ = Phase::drive;
        continue;
      }
      return clamp(0.0, gains_.k_alpha * alpha);
    }
    if (std::abs(alpha) > kTurnAgain) {
      // Overshot, or pushed off by slip: face it again rather than orbit it.
      phase_ = Phase::turn;
      continue;
    }
    return clamp(gains_.k_rho * rho, gains_.k_alpha * alpha);
  }
  return {};
}

Twist2D PoseStabilizer::update(const Pose2D& pose, double pivot) {
  if (done_) return {};
  const double dx =
      goal_.x + pivot * std::cos(goal_.theta) - (pose.x + pivot * std::cos(pose.theta));
  const double dy =
      goal_.y + pivot * std::sin(goal_.theta) - (pose.y + pivot * std::sin(pose.theta));
  const double rho = std::hypot(dx, dy);
  const double yaw_error = wrap_angle(goal_.theta - pose.theta);
  // Hysteresis: turning in place shifts a skid-steer base a little; only drive again when that
  // took it clearly out of the tolerance.
  if (rho <= gains_.position_tolerance) turning_only_ = true;
  if (rho > 2 * gains_.position_tolerance) turning_only_ = false;
  if (turning_only_) {
    if (std::abs(yaw_error) <= gains_.yaw_tolerance) {
      done_ = true;
      return {};
    }
    return {0.0, std::clamp(gains_.k_yaw * yaw_error, -gains_.max_omega, gains_.max_omega)};
  }
  double alpha = wrap_angle(std::atan2(dy, dx) - pose.theta);
  double direction = 1.0;
  if (std::abs(alpha) > std::numbers::pi / 2) {  // the goal is behind: back up to it
    direction = -1.0;
    alpha = wrap_angle(alpha + std::numbers::pi);
  }
  const double omega = std::clamp(gains_.k_alpha * alpha, -gains_.max_omega, gains_.max_omega);
  if (std::abs(alpha) > gains_.heading_tolerance) return {0.0, omega};
  const double v = direction * gains_.k_rho * rho * std::cos(alpha);
  return {std::clamp(v, -gains_.max_v, gains_.max_v), omega};
}

}  // namespace porthos::control
