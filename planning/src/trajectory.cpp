#include "porthos/planning/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace porthos::planning {

namespace {

using Vec = std::vector<double>;

double norm(const Vec& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

Vec lerp(const Vec& a, const Vec& b, double f) {
  Vec out(a.size());
  for (std::size_t j = 0; j < a.size(); ++j) out[j] = a[j] + f * (b[j] - a[j]);
  return out;
}

// The path resampled at steps of at most `resolution`, duplicates dropped, at least 2 segments.
std::vector<Vec> resample(const std::vector<Vec>& path, double resolution) {
  std::vector<Vec> out{path.front()};
  for (std::size_t i = 1; i < path.size(); ++i) {
    Vec d(path[i].size());
    for (std::size_t j = 0; j < d.size(); ++j) d[j] = path[i][j] - path[i - 1][j];
    const double length = norm(d);
    if (length < 1e-12) continue;
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / resolution)));
    for (int k = 1; k <= pieces; ++k) out.push_back(lerp(path[i - 1], path[i], double(k) / pieces));
  }
  if (out.size() == 2) out.insert(out.begin() + 1, lerp(out[0], out[1], 0.5));
  return out;
}

}  // namespace

double path_length(const std::vector<std::vector<double>>& path) {
  double total = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    double s = 0.0;
    for (std::size_t j = 0; j < path[i].size(); ++j) {
      s += (path[i][j] - path[i - 1][j]) * (path[i][j] - path[i - 1][j]);
    }
    total += std::sqrt(s);
  }
  return total;
}

std::vector<std::vector<double>> round_corners(
    const std::vector<std::vector<double>>& path, double radius,
    const std::function<bool(const std::vector<double>&, const std::vector<double>&)>& valid_motion,
    int pieces) {
  if (path.size() < 3) return path;
  std::vector<Vec> out{path.front()};
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Vec& a = out.back();  // where the previous blend (or the path) left off
    const Vec& b = path[i];
    const Vec& c = path[i + 1];
    const double in = path_length({a, b});
    const double outgoing = path_length({b, c});
    double r = std::min({radius, 0.45 * in, 0.45 * outgoing});
    bool blended = false;
    for (int attempt = 0; attempt < 4 && r > 1e-6 && !blended; ++attempt, r *= 0.5) {
      const Vec entry = lerp(b, a, r / in);
      const Vec exit = lerp(b, c, r / outgoing);
      std::vector<Vec> curve{entry};
      for (int k = 1; k <= pieces; ++k) {
        const double t = double(k) / pieces;
        Vec q(b.size());
        for (std::size_t j = 0; j < q.size(); ++j) {
          q[j] = (1 - t) * (1 - t) * entry[j] + 2 * t * (1 - t) * b[j] + t * t * exit[j];
        }
        curve.push_back(std::move(q));
      }
      blended = valid_motion(a, entry);
      for (std::size_t k = 1; k < curve.size() && blended; ++k) {
        blended = valid_motion(curve[k - 1], curve[k]);
      }
      if (blended) out.insert(out.end(), curve.begin(), curve.end());
    }
    if (!blended) out.push_back(b);
  }
  out.push_back(path.back());
  return out;
}

Trajectory time_parameterize(const std::vector<std::vector<double>>& path,
                             const TimingLimits& limits, const TimingOptions& options) {
  if (path.empty()) throw std::invalid_argument("empty path");
  const std::size_t dof = path.front().size();
  Trajectory out;
  if (path_length(path) < 1e-12) {
    out.time = {0.0};
    out.positions = {path.front()};
    out.velocities = {Vec(dof, 0.0)};
    out.accelerations = {Vec(dof, 0.0)};
    return out;
  }
  const auto p = resample(path, options.resolution);
  const std::size_t n = p.size() - 1;  // segments

  // Half of each joint's acceleration goes to speeding up and slowing down along the path, half to
  // turning at the samples, so their sum stays within the limit.
  std::vector<Vec> u(n, Vec(dof));
  Vec length(n), speed_limit(n), accel_limit(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < dof; ++j) u[i][j] = p[i + 1][j] - p[i][j];
    length[i] = norm(u[i]);
    for (double& x : u[i]) x /= length[i];
    speed_limit[i] = accel_limit[i] = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < dof; ++j) {
      const double c = std::abs(u[i][j]);
      if (c < 1e-12) continue;
      speed_limit[i] = std::min(speed_limit[i], limits.velocity[j] / c);
      accel_limit[i] = std::min(accel_limit[i], 0.5 * limits.acceleration[j] / c);
    }
  }
  // Bound on the squared path speed at each sample.
  Vec b(n + 1, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    double bound = std::min(speed_limit[k - 1], speed_limit[k]);
    bound *= bound;
    const double span = 0.5 * (length[k - 1] + length[k]);
    for (std::size_t j = 0; j < dof; ++j) {
      const double turn = std::abs(u[k][j] - u[k - 1][j]);
      if (turn < 1e-12) continue;
      // Turning over the span of the neighbouring segments...
      bound = std::min(bound, 0.5 * limits.acceleration[j] * span / turn);
      // ...and within one output sample, where a sharp corner's velocity change lands.
      const double within_sample = limits.acceleration[j] * options.dt / turn;
      bound = std::min(bound, within_sample * within_sample);
    }
    b[k] = bound;
  }
  for (std::size_t k = 0; k < n; ++k)
    b[k + 1] = std::min(b[k + 1], b[k] + 2 * accel_limit[k] * length[k]);
  for (std::size_t k = n; k > 0; --k)
    b[k - 1] = std::min(b[k - 1], b[k] + 2 * accel_limit[k - 1] * length[k - 1]);

  Vec speed(n + 1), start(n + 1, 0.0);
  for (std::size_t k = 0; k <= n; ++k) speed[k] = std::sqrt(std::max(b[k], 0.0));
  for (std::size_t i = 0; i < n; ++i)
    start[i + 1] = start[i] + 2 * length[i] / (speed[i] + speed[i + 1]);

  // Sample at dt: constant path acceleration within a segment.
  const double total = start[n];
  const int samples = std::max(2, static_cast<int>(std::ceil(total / options.dt)) + 1);
  std::size_t i = 0;
  for (int s = 0; s < samples; ++s) {
    const double t = std::min(total, s * options.dt);
    while (i + 1 < n && start[i + 1] <= t) ++i;
    const double tau = t - start[i];
    const double a = (speed[i + 1] * speed[i + 1] - speed[i] * speed[i]) / (2 * length[i]);
    const double along = std::min(length[i], speed[i] * tau + 0.5 * a * tau * tau);
    const double v = speed[i] + a * tau;
    Vec q(dof), qd(dof);
    for (std::size_t j = 0; j < dof; ++j) {
      q[j] = p[i][j] + u[i][j] * along;
      qd[j] = u[i][j] * v;
    }
    out.time.push_back(t);
    out.positions.push_back(std::move(q));
    out.velocities.push_back(std::move(qd));
  }
  out.positions.back() = path.back();
  out.velocities.back().assign(dof, 0.0);
  out.velocities.front().assign(dof, 0.0);
  // Accelerations by central differences of the sampled velocities (turning included).
  out.accelerations.assign(out.time.size(), Vec(dof, 0.0));
  for (std::size_t k = 1; k + 1 < out.time.size(); ++k) {
    const double span = out.time[k + 1] - out.time[k - 1];
    for (std::size_t j = 0; j < dof; ++j) {
      out.accelerations[k][j] = (out.velocities[k + 1][j] - out.velocities[k - 1][j]) / span;
    }
  }
  return out;
}

void Trajectory::sample(double t, std::vector<double>& q, std::vector<double>& qd,
                        std::vector<double>& qdd) const {
  if (time.empty()) return;
  const std::size_t dof = positions.front().size();
  q.resize(dof);
  qd.resize(dof);
  qdd.resize(dof);
  if (t <= time.front() || time.size() == 1) {
    q = positions.front();
    qd = velocities.front();
    qdd = accelerations.front();
    return;
  }
  if (t >= time.back()) {
    q = positions.back();
    qd.assign(dof, 0.0);
    qdd.assign(dof, 0.0);
    return;
  }
  const auto it = std::upper_bound(time.begin(), time.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - time.begin()) - 1;
  const double h = time[k + 1] - time[k];
  const double f = (t - time[k]) / h;
  // Cubic Hermite positions (matching the velocities at both ends), linear velocity/acceleration.
  const double h00 = 2 * f * f * f - 3 * f * f + 1;
  const double h10 = f * f * f - 2 * f * f + f;
  const double h01 = -2 * f * f * f + 3 * f * f;
  const double h11 = f * f * f - f * f;
  for (std::size_t j = 0; j < dof; ++j) {
    q[j] = h00 * positions[k][j] + h10 * h * velocities[k][j] + h01 * positions[k + 1][j] +
           h11 * h * velocities[k + 1][j];
    qd[j] = velocities[k][j] + f * (velocities[k + 1][j] - velocities[k][j]);
    qdd[j] = accelerations[k][j] + f * (accelerations[k + 1][j] - accelerations[k][j]);
  }
}

}  // namespace porthos::planning
