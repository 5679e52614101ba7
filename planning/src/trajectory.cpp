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

namespace {

// The discretised path of the phase-plane method: at each vertex the unit tangent u and the
// curvature kappa = du/ds (per joint), and the length of each segment.
struct PathGeometry {
  std::vector<Vec> u;      // per vertex
  std::vector<Vec> kappa;  // per vertex
  Vec length;              // per segment
};

PathGeometry geometry_of(const std::vector<Vec>& p) {
  const std::size_t n = p.size() - 1;
  const std::size_t dof = p.front().size();
  std::vector<Vec> segment(n, Vec(dof));
  PathGeometry g;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < dof; ++j) segment[i][j] = p[i + 1][j] - p[i][j];
    const double length = norm(segment[i]);
    for (double& x : segment[i]) x /= length;
    g.length.push_back(length);
  }
  g.u.assign(n + 1, Vec(dof, 0.0));
  g.kappa.assign(n + 1, Vec(dof, 0.0));
  g.u.front() = segment.front();
  g.u.back() = segment.back();
  for (std::size_t k = 1; k < n; ++k) {
    Vec mean(dof);
    for (std::size_t j = 0; j < dof; ++j) mean[j] = segment[k - 1][j] + segment[k][j];
    const double m = norm(mean);
    const double span = 0.5 * (g.length[k - 1] + g.length[k]);
    for (std::size_t j = 0; j < dof; ++j) {
      g.u[k][j] = m > 1e-12 ? mean[j] / m : segment[k][j];
      g.kappa[k][j] = (segment[k][j] - segment[k - 1][j]) / span;
    }
  }
  return g;
}

// The path accelerations a that keep every joint within its acceleration limit at a vertex
// where the squared path speed is x: |kappa_j x + u_j a| <= A_j. Empty (lo > hi) when no a does.
struct Interval {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
};

Interval admissible(const PathGeometry& g, std::size_t k, double x, const TimingLimits& limits) {
  Interval out;
  for (std::size_t j = 0; j < limits.acceleration.size(); ++j) {
    const double u = g.u[k][j];
    const double base = g.kappa[k][j] * x;
    const double a_max = limits.acceleration[j];
    if (std::abs(u) < 1e-12) {
      if (std::abs(base) > a_max) return {1.0, -1.0};
      continue;
    }
    const double first = (-a_max - base) / u;
    const double second = (a_max - base) / u;
    out.lo = std::max(out.lo, std::min(first, second));
    out.hi = std::min(out.hi, std::max(first, second));
  }
  return out;
}

// The largest squared path speed at vertex k the velocity limits allow.
double velocity_bound(const PathGeometry& g, std::size_t k, const TimingLimits& limits) {
  double bound = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < limits.velocity.size(); ++j) {
    const double c = std::abs(g.u[k][j]);
    if (c > 1e-12) bound = std::min(bound, (limits.velocity[j] / c) * (limits.velocity[j] / c));
  }
  return bound;
}

// Backward pass: the largest squared speed at each vertex from which the rest of the path can
// still be followed to a stop (the controllable sets of TOPP-RA, on the discretised path).
Vec controllable(const PathGeometry& g, const TimingLimits& limits) {
  const std::size_t n = g.length.size();
  Vec k_max(n + 1, 0.0);
  for (std::size_t k = n; k-- > 0;) {
    const double h = g.length[k];
    const auto feasible = [&](double x) {
      const auto a = admissible(g, k, x, limits);
      return a.lo <= a.hi && x + 2 * a.lo * h <= k_max[k + 1] && x + 2 * a.hi * h >= 0.0;
    };
    double lo = 0.0;
    double hi = std::min(velocity_bound(g, k, limits), 1e6);
    if (feasible(hi)) {
      lo = hi;
    } else {
      for (int i = 0; i < 60 && hi - lo > 1e-12 * (1 + hi); ++i) {
        const double mid = 0.5 * (lo + hi);
        (feasible(mid) ? lo : hi) = mid;
      }
    }
    k_max[k] = lo;
  }
  return k_max;
}

// Forward pass: as fast as the controllable sets allow. Returns the squared speeds at the
// vertices and the path acceleration on each segment.
std::pair<Vec, Vec> fastest_profile(const PathGeometry& g, const TimingLimits& limits) {
  const std::size_t n = g.length.size();
  const Vec k_max = controllable(g, limits);
  Vec x(n + 1, 0.0), a(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const auto range = admissible(g, k, x[k], limits);
    const double h = g.length[k];
    a[k] = std::min(range.hi, (k_max[k + 1] - x[k]) / (2 * h));
    a[k] = std::max(a[k], std::min(range.lo, range.hi));
    x[k + 1] = std::clamp(x[k] + 2 * a[k] * h, 0.0, k_max[k + 1]);
    a[k] = (x[k + 1] - x[k]) / (2 * h);
  }
  return {x, a};
}

// The worst ratio of a sample's velocity, or of a forward difference of velocity between two
// samples, to its limit.
double worst_ratio(const Trajectory& t, const TimingLimits& limits) {
  double worst = 0.0;
  for (std::size_t k = 0; k < t.time.size(); ++k) {
    for (std::size_t j = 0; j < limits.velocity.size(); ++j) {
      worst = std::max(worst, std::abs(t.velocities[k][j]) / limits.velocity[j]);
      if (k + 1 == t.time.size()) continue;
      const double dv = t.velocities[k + 1][j] - t.velocities[k][j];
      const double accel = std::abs(dv) / (t.time[k + 1] - t.time[k]);
      worst = std::max(worst, std::sqrt(accel / limits.acceleration[j]));
    }
  }
  return worst;
}

}  // namespace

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
  auto p = resample(path, options.resolution);
  p.back() = path.back();
  const auto g = geometry_of(p);
  const auto [x, a] = fastest_profile(g, limits);
  const std::size_t n = g.length.size();
  out.time.assign(n + 1, 0.0);
  out.velocities.assign(n + 1, Vec(dof, 0.0));
  out.accelerations.assign(n + 1, Vec(dof, 0.0));
  for (std::size_t k = 0; k <= n; ++k) {
    const double speed = std::sqrt(x[k]);
    if (k > 0) {
      out.time[k] =
          out.time[k - 1] + 2 * g.length[k - 1] / std::max(std::sqrt(x[k - 1]) + speed, 1e-12);
    }
    const double path_acceleration = k < n ? a[k] : a[n - 1];
    for (std::size_t j = 0; j < dof; ++j) {
      out.velocities[k][j] = g.u[k][j] * speed;
      out.accelerations[k][j] = g.kappa[k][j] * x[k] + g.u[k][j] * path_acceleration;
    }
  }
  out.positions = std::move(p);
  // The samples are what a controller steps through: where the discretisation leaves one a
  // little over a limit, the whole trajectory slows by that little (velocities by c, their
  // differences by c^2).
  if (const double c = worst_ratio(out, limits); c > 1.0) {
    for (double& t : out.time) t *= c * 1.0005;
    for (auto& v : out.velocities) {
      for (double& q : v) q /= c * 1.0005;
    }
    for (auto& acc : out.accelerations) {
      for (double& q : acc) q /= (c * 1.0005) * (c * 1.0005);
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
