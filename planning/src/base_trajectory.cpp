#include "porthos/planning/base_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace porthos::planning {

namespace {

double lerp(double a, double b, double s) { return a + (b - a) * s; }

// The segment of `time` holding t and the fraction into it.
std::pair<std::size_t, double> locate(const std::vector<double>& time, double t) {
  if (time.size() < 2 || t <= time.front()) return {0, 0.0};
  if (t >= time.back()) return {time.size() - 2, 1.0};
  const auto it = std::upper_bound(time.begin(), time.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - time.begin()) - 1;
  const double span = time[k + 1] - time[k];
  return {k, span > 0.0 ? (t - time[k]) / span : 1.0};
}

}  // namespace

Pose2D BaseTrajectory::pose_at(double t) const {
  if (poses.size() == 1) return poses.front();
  const auto [k, s] = locate(time, t);
  const Pose2D& a = poses[k];
  const Pose2D& b = poses[k + 1];
  return {lerp(a.x, b.x, s), lerp(a.y, b.y, s),
          wrap_angle(a.theta + wrap_angle(b.theta - a.theta) * s)};
}

Twist2D BaseTrajectory::twist_at(double t) const {
  if (twists.size() == 1) return twists.front();
  const auto [k, s] = locate(time, t);
  return {lerp(twists[k].v, twists[k + 1].v, s), lerp(twists[k].omega, twists[k + 1].omega, s)};
}

std::vector<Pose2D> dense_path(const std::vector<Pose2D>& states,
                               const std::vector<BaseControl>& controls, double step) {
  std::vector<Pose2D> out;
  if (states.empty()) return out;
  out.push_back(states.front());
  for (std::size_t i = 0; i < controls.size() && i + 1 < states.size(); ++i) {
    const auto& control = controls[i];
    const int n = std::max(1, static_cast<int>(std::ceil(control.duration / step - 1e-9)));
    for (int k = 1; k < n; ++k) {
      out.push_back(integrate_twist(states[i], control.twist, control.duration * k / n));
    }
    out.push_back(states[i + 1]);
  }
  return out;
}

double signed_displacement(const Pose2D& from, const Pose2D& to) {
  const double dx = to.x - from.x;
  const double dy = to.y - from.y;
  const double heading = from.theta + wrap_angle(to.theta - from.theta) / 2;
  const double along = dx * std::cos(heading) + dy * std::sin(heading);
  const double distance = std::hypot(dx, dy);
  return along < 0.0 ? -distance : distance;
}

double path_length(const std::vector<Pose2D>& path) {
  double length = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    length += std::hypot(path[k].x - path[k - 1].x, path[k].y - path[k - 1].y);
  }
  return length;
}

// Time-optimal timing along the path (the classic forward/backward pass): each segment gets a
// "full speed" duration du (the slower of translation at max_v and rotation at max_omega), the
// speed is a fraction s of full speed at each node, bounded by the accelerations over the
// segments and by the twist jump at kinks.
BaseTrajectory time_parameterize(const std::vector<Pose2D>& dense, const BaseMotionLimits& limits) {
  BaseTrajectory out;
  const std::size_t n = dense.size();
  if (n == 0) return out;
  if (n == 1) {
    out.time = {0.0};
    out.poses = dense;
    out.twists = {Twist2D{}};
    return out;
  }
  // Per segment: displacement, rotation, full-speed duration, rates at full speed.
  std::vector<double> dl(n - 1), dth(n - 1), du(n - 1), rate_v(n - 1), rate_w(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    dl[k] = signed_displacement(dense[k], dense[k + 1]);
    dth[k] = wrap_angle(dense[k + 1].theta - dense[k].theta);
    du[k] = std::max(std::abs(dl[k]) / limits.max_v, std::abs(dth[k]) / limits.max_omega);
    rate_v[k] = du[k] > 0.0 ? dl[k] / du[k] : 0.0;
    rate_w[k] = du[k] > 0.0 ? dth[k] / du[k] : 0.0;
  }
  // Speed fraction at each node: at rest at both ends, at most 1, and kinks limited.
  std::vector<double> s(n, 1.0);
  s.front() = 0.0;
  s.back() = 0.0;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double jump_v = std::abs(rate_v[k] - rate_v[k - 1]);
    const double jump_w = std::abs(rate_w[k] - rate_w[k - 1]);
    if (jump_v > 0.0) s[k] = std::min(s[k], limits.max_accel * limits.blend_time / jump_v);
    if (jump_w > 0.0) s[k] = std::min(s[k], limits.max_alpha * limits.blend_time / jump_w);
  }
  // The largest change of s^2 a segment allows within the accelerations.
  auto ds2 = [&](std::size_t k) {
    double bound = std::numeric_limits<double>::infinity();
    if (du[k] <= 0.0) return bound;
    if (dl[k] != 0.0)
      bound = std::min(bound, 2 * limits.max_accel * du[k] * du[k] / std::abs(dl[k]));
    if (dth[k] != 0.0)
      bound = std::min(bound, 2 * limits.max_alpha * du[k] * du[k] / std::abs(dth[k]));
    return bound;
  };
  for (std::size_t k = 0; k + 1 < n; ++k) {
    s[k + 1] = std::min(s[k + 1], std::sqrt(s[k] * s[k] + ds2(k)));
  }
  for (std::size_t k = n - 1; k > 0; --k) {
    s[k - 1] = std::min(s[k - 1], std::sqrt(s[k] * s[k] + ds2(k - 1)));
  }
  out.time.assign(n, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double mean = (s[k] + s[k + 1]) / 2;
    out.time[k + 1] = out.time[k] + (du[k] > 0.0 ? du[k] / std::max(mean, 1e-6) : 0.0);
  }
  out.poses = dense;
  out.twists.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    // At a node, the mean of the adjacent segments' rates, scaled to the node's speed.
    double v = 0.0;
    double w = 0.0;
    int count = 0;
    for (std::size_t seg : {k - 1, k}) {
      if (seg >= n - 1) continue;  // wraps for k = 0
      v += rate_v[seg];
      w += rate_w[seg];
      ++count;
    }
    out.twists[k] = {s[k] * v / count, s[k] * w / count};
  }
  return out;
}

double distance_to_path(const std::vector<Pose2D>& path, double x, double y, std::size_t& hint) {
  if (path.empty()) return 0.0;
  if (path.size() == 1) return std::hypot(path[0].x - x, path[0].y - y);
  // A short window: moving on continuously the hint cannot jump to a later pass of a path that
  // comes back near itself.
  constexpr std::size_t kBack = 5;
  constexpr std::size_t kAhead = 20;
  const std::size_t first = hint > kBack ? hint - kBack : 0;
  const std::size_t last = std::min(path.size() - 1, hint + kAhead);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = first; k < last; ++k) {
    const double ax = path[k].x, ay = path[k].y;
    const double bx = path[k + 1].x - ax, by = path[k + 1].y - ay;
    const double length2 = bx * bx + by * by;
    const double u =
        length2 > 0.0 ? std::clamp(((x - ax) * bx + (y - ay) * by) / length2, 0.0, 1.0) : 0.0;
    const double d = std::hypot(ax + u * bx - x, ay + u * by - y);
    if (d < best) {
      best = d;
      hint = k;
    }
  }
  return best;
}

}  // namespace porthos::planning
