#pragma once
// Time parameterisation: a joint-space path becomes a trajectory of (t, q, qdot, qddot) samples
// within each joint's velocity and acceleration limits, as fast as they allow along the path.
//
// The path is resampled finely; every sample's path speed is bounded by the velocity limits and
// by how sharply the path turns there (the acceleration limits), then a forward and a backward
// pass bound the path acceleration: the classic phase-plane integration on a discrete path.

#include <functional>
#include <vector>

namespace porthos::planning {

struct Trajectory {
  std::vector<double> time;                    // s, from 0
  std::vector<std::vector<double>> positions;  // one vector per sample (the path's joints)
  std::vector<std::vector<double>> velocities;
  std::vector<std::vector<double>> accelerations;

  double duration() const { return time.empty() ? 0.0 : time.back(); }
  bool empty() const { return time.empty(); }
  // Interpolated sample at time t (clamped to [0, duration]).
  void sample(double t, std::vector<double>& q, std::vector<double>& qd,
              std::vector<double>& qdd) const;
};

struct TimingLimits {
  std::vector<double> velocity;      // per joint
  std::vector<double> acceleration;  // per joint
};

struct TimingOptions {
  double resolution = 0.01;  // rad, path resampling step
  double dt = 0.01;          // s, output sample period
};

// `path` has at least one waypoint; the trajectory starts and ends at rest.
Trajectory time_parameterize(const std::vector<std::vector<double>>& path,
                             const TimingLimits& limits, const TimingOptions& options = {});

// Replaces each interior corner of `path` by a quadratic Bezier blend that leaves and rejoins the
// path at up to `radius` (joint-space distance) from the corner, so the trajectory need not stop
// there. Each blend shrinks (halving, three times) until `valid_motion` accepts all its pieces;
// a corner no blend fits stays sharp.
std::vector<std::vector<double>> round_corners(
    const std::vector<std::vector<double>>& path, double radius,
    const std::function<bool(const std::vector<double>&, const std::vector<double>&)>& valid_motion,
    int pieces = 8);

// Sum of the joint-space lengths of the path's segments.
double path_length(const std::vector<std::vector<double>>& path);

}  // namespace porthos::planning
