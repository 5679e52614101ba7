#include "porthos/planning/diff_drive.hpp"

#include <cmath>
#include <numbers>

namespace porthos::planning {

WheelSpeeds wheel_speeds_for(const DriveGeometry& drive, const Twist2D& twist) {
  const double half_track = 0.5 * drive.wheel_separation;
  return {(twist.v - twist.omega * half_track) / drive.wheel_radius,
          (twist.v + twist.omega * half_track) / drive.wheel_radius};
}

Twist2D twist_from_wheels(const DriveGeometry& drive, const WheelSpeeds& wheels) {
  return {drive.wheel_radius * (wheels.right + wheels.left) / 2.0,
          drive.wheel_radius * (wheels.right - wheels.left) / drive.wheel_separation};
}

Pose2D integrate_twist(const Pose2D& pose, const Twist2D& twist, double dt) {
  const double dtheta = twist.omega * dt;
  double dx = 0.0;
  double dy = 0.0;
  if (std::abs(dtheta) < 1e-9) {
    // Second-order expansion of the arc avoids dividing by a vanishing omega.
    const double mid = pose.theta + 0.5 * dtheta;
    dx = twist.v * dt * std::cos(mid);
    dy = twist.v * dt * std::sin(mid);
  } else {
    const double radius = twist.v / twist.omega;
    dx = radius * (std::sin(pose.theta + dtheta) - std::sin(pose.theta));
    dy = -radius * (std::cos(pose.theta + dtheta) - std::cos(pose.theta));
  }
  return {pose.x + dx, pose.y + dy, wrap_angle(pose.theta + dtheta)};
}

double wrap_angle(double angle) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double wrapped = std::fmod(angle + std::numbers::pi, two_pi);
  if (wrapped <= 0.0) wrapped += two_pi;
  return wrapped - std::numbers::pi;
}

}  // namespace porthos::planning
