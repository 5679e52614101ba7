#pragma once
// Base paths and their timing. A base plan is a sequence of (v, omega) controls, each held for a
// duration from a path state; `dense_path` integrates them into closely spaced poses, and
// `time_parameterize` times such a dense path within the drive's speed and acceleration limits
// so the velocity is continuous, starting and ending at rest (the thesis's executor stopped at
// every state instead).

#include <vector>

#include "porthos/planning/diff_drive.hpp"

namespace porthos::planning {

struct BaseControl {
  Twist2D twist;
  double duration = 0.0;  // s
};

struct BaseMotionLimits {
  double max_v = 1.0;        // m/s
  double max_omega = 0.785;  // rad/s
  double max_accel = 0.5;    // m/s^2
  double max_alpha = 1.5;    // rad/s^2
  // A jump of the twist between two path segments (a kink in curvature) is allowed when the
  // drive's acceleration limits absorb it within this time; the speed is reduced until it does.
  double blend_time = 0.1;  // s
};

struct BaseTrajectory {
  std::vector<double> time;  // s, from 0
  std::vector<Pose2D> poses;
  std::vector<Twist2D> twists;  // body frame (v along the heading)

  double duration() const { return time.empty() ? 0.0 : time.back(); }
  // Pose and twist at time t (clamped to the ends), linearly interpolated.
  Pose2D pose_at(double t) const;
  Twist2D twist_at(double t) const;
};

// Poses along the controls from `states[i]`, every `step` s (and at each control's end, which
// is `states[i + 1]`). `states` has one more entry than `controls`.
std::vector<Pose2D> dense_path(const std::vector<Pose2D>& states,
                               const std::vector<BaseControl>& controls, double step = 0.05);

// Forward (or, negative, reverse) distance along the path and the heading change between two
// close poses.
double signed_displacement(const Pose2D& from, const Pose2D& to);

// The poses the final correction sweeps from a path's `end` onto `goal` (the smooth controller's
// stabilizer): turn to face the goal forwards or backwards, whichever turns less, drive straight
// to it, turn to its yaw; every `step` m and `turn_step` rad, both ends included.
std::vector<Pose2D> closing_motion(const Pose2D& end, const Pose2D& goal, double step = 0.01,
                                   double turn_step = 0.01);

// Distance travelled in the plane along a path.
double path_length(const std::vector<Pose2D>& path);

BaseTrajectory time_parameterize(const std::vector<Pose2D>& dense, const BaseMotionLimits& limits);

// The distance from (x, y) to the polyline through `path`'s positions, searching the few
// segments around `hint` (call it as the robot moves); `hint` moves to the nearest segment.
double distance_to_path(const std::vector<Pose2D>& path, double x, double y, std::size_t& hint);

}  // namespace porthos::planning
