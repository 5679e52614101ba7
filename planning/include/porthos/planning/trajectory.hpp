#pragma once
// Time parameterisation: a joint-space path becomes a trajectory of (t, q, qdot, qddot) samples
// within each joint's velocity and acceleration limits, nearly as fast as they allow.
//
// The path is resampled finely (the samples are its vertices). A phase-plane pass (forward and
// backward, the velocity limits and the turns bounding the speed at each vertex) gives the
// first vertex times; they are then stretched locally until the samples themselves keep the
// limits: every sample's velocity within the velocity limits, and every forward difference of
// velocity between consecutive samples within the acceleration limits (what a controller that
// steps through the samples sees).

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
  double resolution = 0.01;  // rad, path resampling step (the spacing of the samples)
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
