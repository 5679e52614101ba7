#pragma once
// Feedback laws that drive the base along a planned path (pure functions and small state
// machines; the simulation thread runs them through execution::BaseExecution).

#include <cstddef>
#include <vector>

#include "porthos/planning/diff_drive.hpp"

namespace porthos::control {

// Kanayama et al. (1990) trajectory tracking: the reference twist fed forward, plus feedback on
// the pose error expressed in the robot's frame (e_x ahead, e_y to the left, e_theta):
//   v = v_r cos(e_theta) + k_x e_x,  omega = omega_r + v_r (k_y e_y + k_theta sin(e_theta)).
// k_theta = 2 sqrt(k_y) damps the lateral error critically.
struct TrackingGains {
  double k_x = 2.0;       // 1/s
  double k_y = 36.0;      // 1/m^2
  double k_theta = 12.0;  // 1/m
};
planning::Twist2D kanayama(const planning::Pose2D& actual, const planning::Pose2D& reference,
                           const planning::Twist2D& reference_twist, const TrackingGains& gains);

// The thesis's executor (3.6.4.1), as written: for each waypoint, turn in place with
// omega = k_alpha * alpha until facing it, then drive with v = k_rho * rho, omega = k_alpha * alpha
// until there; after the last, turn to the final yaw with omega = k_final * error.
struct WaypointGains {
  double k_alpha = 5.0;
  double k_rho = 1.0;
  double k_final = 3.0;              // the thesis code's final-yaw gain
  double heading_tolerance = 0.003;  // rad
  double distance_tolerance = 0.03;  // m
  double yaw_tolerance = 0.003;      // rad
  double max_v = 1.0;                // m/s
  double max_omega = 1.0;            // rad/s
};

class WaypointFollower {
 public:
  WaypointFollower(std::vector<planning::Pose2D> waypoints, double final_yaw, WaypointGains gains);

  // The command for the robot at `pose`; zero once done.
  planning::Twist2D update(const planning::Pose2D& pose);
  bool done() const { return phase_ == Phase::done; }
  std::size_t waypoint() const { return next_; }  // index of the waypoint being approached
  std::size_t waypoints() const { return waypoints_.size(); }
  // Where the robot is heading now: the waypoint, or the final yaw at the last one.
  planning::Pose2D target() const;

 private:
  enum class Phase { turn, drive, final_turn, done };
  void advance();

  std::vector<planning::Pose2D> waypoints_;
  double final_yaw_;
  WaypointGains gains_;
  Phase phase_ = Phase::turn;
  std::size_t next_ = 0;
};

// Brings the base onto a nearby pose (the smooth controller's last centimetres): while farther
// than the position tolerance, face the goal point forwards or backwards, whichever turns less
// (never more than 90 degrees), and drive to it; then turn to the goal's yaw. Turning in place
// shifts a skid-steer base: it turns about a point `pivot` ahead of base_link (the load on its
// axles is uneven), so the law steers that point onto the goal's pivot point, which turning
// leaves in place; hysteresis absorbs what the estimate of `pivot` misses.
struct StabilizerGains {
  double k_rho = 1.0;
  double k_alpha = 2.0;
  double k_yaw = 2.0;                 // the final turn
  double heading_tolerance = 0.1;     // rad: drive once facing the goal this well
  double position_tolerance = 0.006;  // m
  double yaw_tolerance = 0.0025;      // rad
  double max_v = 0.2;
  double max_omega = 0.5;
};

class PoseStabilizer {
 public:
  PoseStabilizer(planning::Pose2D goal, StabilizerGains gains) : goal_(goal), gains_(gains) {}
  // `pivot`: m ahead of base_link about which the base turns in place (0 for a unicycle).
  planning::Twist2D update(const planning::Pose2D& pose, double pivot = 0.0);
  bool done() const { return done_; }
  const planning::Pose2D& goal() const { return goal_; }

 private:
  planning::Pose2D goal_;
  StabilizerGains gains_;
  bool turning_only_ = false;
  bool done_ = false;
};

}  // namespace porthos::control
