#include "porthos/planning/base_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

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

namespace {

// Per segment of a dense path: displacement, rotation, full-speed duration (the slower of
// translation at max_v and rotation at max_omega) and the rates at full speed.
struct Segments {
  std::vector<double> dl, dth, du, rate_v, rate_w;
};

Segments segments_of(const std::vector<Pose2D>& dense, const BaseMotionLimits& limits) {
  const std::size_t n = dense.size() - 1;
  Segments g;
  for (std::size_t k = 0; k < n; ++k) {
    const double dl = signed_displacement(dense[k], dense[k + 1]);
    const double dth = wrap_angle(dense[k + 1].theta - dense[k].theta);
    const double du = std::max(std::abs(dl) / limits.max_v, std::abs(dth) / limits.max_omega);
    g.dl.push_back(dl);
    g.dth.push_back(dth);
    g.du.push_back(du);
    g.rate_v.push_back(du > 0.0 ? dl / du : 0.0);
    g.rate_w.push_back(du > 0.0 ? dth / du : 0.0);
  }
  return g;
}

// The speed fractions s (of full speed) at the nodes, at most `cap`, within the accelerations
// over each segment (the classic forward/backward pass on s^2).
std::vector<double> speed_fractions(const Segments& g, std::vector<double> s,
                                    const BaseMotionLimits& limits) {
  const std::size_t n = s.size();
  const auto ds2 = [&](std::size_t k) {
    double bound = std::numeric_limits<double>::infinity();
    if (g.du[k] <= 0.0) return bound;
    const double du2 = g.du[k] * g.du[k];
    if (g.dl[k] != 0.0) bound = std::min(bound, 2 * limits.max_accel * du2 / std::abs(g.dl[k]));
    if (g.dth[k] != 0.0) bound = std::min(bound, 2 * limits.max_alpha * du2 / std::abs(g.dth[k]));
    return bound;
  };
  for (std::size_t k = 0; k + 1 < n; ++k)
    s[k + 1] = std::min(s[k + 1], std::sqrt(s[k] * s[k] + ds2(k)));
  for (std::size_t k = n - 1; k > 0; --k)
    s[k - 1] = std::min(s[k - 1], std::sqrt(s[k] * s[k] + ds2(k - 1)));
  return s;
}

// Times and node twists for the speed fractions: at a node, the mean of the adjacent segments'
// rates scaled to the node's speed.
BaseTrajectory timed(const std::vector<Pose2D>& dense, const Segments& g,
                     const std::vector<double>& s) {
  const std::size_t n = dense.size();
  BaseTrajectory out;
  out.time.assign(n, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double mean = (s[k] + s[k + 1]) / 2;
    out.time[k + 1] = out.time[k] + (g.du[k] > 0.0 ? g.du[k] / std::max(mean, 1e-6) : 0.0);
  }
  out.poses = dense;
  out.twists.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    double v = 0.0;
    double w = 0.0;
    int count = 0;
    for (std::size_t seg : {k - 1, k}) {
      if (seg >= n - 1) continue;  // wraps for k = 0
      v += g.rate_v[seg];
      w += g.rate_w[seg];
      ++count;
    }
    out.twists[k] = {s[k] * v / count, s[k] * w / count};
  }
  return out;
}

// The ratio of the twist's change over segment k (what a tracker sees) to the accelerations.
double acceleration_ratio(const BaseTrajectory& t, std::size_t k, const BaseMotionLimits& limits) {
  const double dt = t.time[k + 1] - t.time[k];
  if (dt <= 0.0) return 0.0;
  const double dv = std::abs(t.twists[k + 1].v - t.twists[k].v) / dt;
  const double dw = std::abs(t.twists[k + 1].omega - t.twists[k].omega) / dt;
  return std::max(dv / limits.max_accel, dw / limits.max_alpha);
}

}  // namespace

// Time-optimal timing along the path: speed fractions from the forward/backward pass, then
// lowered where the node twists' change over a segment (which also holds the twist jumps at
// kinks in curvature) still exceeds the accelerations, and the passes run again; a last global
// slow-down covers what the discretisation leaves.
BaseTrajectory time_parameterize(const std::vector<Pose2D>& dense, const BaseMotionLimits& limits) {
  const std::size_t n = dense.size();
  if (n == 0) return {};
  if (n == 1) return {{0.0}, dense, {Twist2D{}}};
  const Segments g = segments_of(dense, limits);
  // At rest at both ends, at most full speed, and kinks limited to start with.
  std::vector<double> cap(n, 1.0);
  cap.front() = 0.0;
  cap.back() = 0.0;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double jump_v = std::abs(g.rate_v[k] - g.rate_v[k - 1]);
    const double jump_w = std::abs(g.rate_w[k] - g.rate_w[k - 1]);
    if (jump_v > 0.0) cap[k] = std::min(cap[k], limits.max_accel * limits.blend_time / jump_v);
    if (jump_w > 0.0) cap[k] = std::min(cap[k], limits.max_alpha * limits.blend_time / jump_w);
  }
  BaseTrajectory out;
  for (int round = 0; round < 30; ++round) {
    bool lowered = false;
    const auto s = speed_fractions(g, cap, limits);
    out = timed(dense, g, s);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double ratio = acceleration_ratio(out, k, limits);
      if (ratio <= 1.0) continue;
      const double scale = 1.0 / std::sqrt(ratio) * 0.99;
      cap[k] = std::min(cap[k], s[k] * scale);
      cap[k + 1] = std::min(cap[k + 1], s[k + 1] * scale);
      lowered = true;
    }
    if (!lowered) break;
  }
  double worst = 0.0;
  for (std::size_t k = 0; k + 1 < n; ++k)
    worst = std::max(worst, acceleration_ratio(out, k, limits));
  if (worst > 1.0) {
    const double c = std::sqrt(worst) * 1.0005;
    for (double& t : out.time) t *= c;
    for (auto& twist : out.twists) twist = {twist.v / c, twist.omega / c};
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

namespace {

void turn(std::vector<Pose2D>& poses, double to, double turn_step) {
  const Pose2D from = poses.back();
  const double delta = wrap_angle(to - from.theta);
  const int n = static_cast<int>(std::ceil(std::abs(delta) / turn_step));
  for (int k = 1; k <= n; ++k) {
    poses.push_back({from.x, from.y, wrap_angle(from.theta + delta * k / n)});
  }
}

}  // namespace

std::vector<Pose2D> closing_motion(const Pose2D& end, const Pose2D& goal, double step,
                                   double turn_step) {
  std::vector<Pose2D> poses{end};
  const double dx = goal.x - end.x;
  const double dy = goal.y - end.y;
  const double distance = std::hypot(dx, dy);
  if (distance > 1e-9) {
    double facing = std::atan2(dy, dx);
    if (std::abs(wrap_angle(facing - end.theta)) > std::numbers::pi / 2) {
      facing = wrap_angle(facing + std::numbers::pi);  // backwards turns less
    }
    turn(poses, facing, turn_step);
    const Pose2D from = poses.back();
    const int n = static_cast<int>(std::ceil(distance / step));
    for (int k = 1; k <= n; ++k) {
      poses.push_back({from.x + dx * k / n, from.y + dy * k / n, from.theta});
    }
  }
  turn(poses, goal.theta, turn_step);
  return poses;
}

}  // namespace porthos::planning
