#include "porthos/planning/dubins_space.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace porthos::planning {

namespace ob = ompl::base;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// How close a word's end must come to the goal (unit turning radius) to count as reaching it.
constexpr double kReach = 1e-6;

double mod2pi(double x) {
  const double v = std::fmod(x, kTwoPi);
  return v < 0.0 ? v + kTwoPi : v;
}

// Where a word's segments lead from (0, 0, alpha): 0 left, 1 straight, 2 right (OMPL's order).
void drive(const ob::DubinsStateSpace::DubinsPathSegmentType* types, const double* lengths,
           double alpha, double& x, double& y, double& phi) {
  x = 0.0;
  y = 0.0;
  phi = alpha;
  for (int k = 0; k < 3; ++k) {
    const double v = lengths[k];
    switch (types[k]) {
      case ob::DubinsStateSpace::DUBINS_LEFT:
        x += std::sin(phi + v) - std::sin(phi);
        y += -std::cos(phi + v) + std::cos(phi);
        phi += v;
        break;
      case ob::DubinsStateSpace::DUBINS_RIGHT:
        x += -std::sin(phi - v) + std::sin(phi);
        y += std::cos(phi - v) - std::cos(phi);
        phi -= v;
        break;
      case ob::DubinsStateSpace::DUBINS_STRAIGHT:
        x += v * std::cos(phi);
        y += v * std::sin(phi);
        break;
    }
  }
}

// How far a word's end lands from the goal (position and heading, unit turning radius).
double miss(int type, const double* lengths, double d, double alpha, double beta) {
  double x = 0, y = 0, phi = 0;
  drive(ob::DubinsStateSpace::dubinsPathType[type], lengths, alpha, x, y, phi);
  return std::hypot(x - d, y) / std::max(1.0, d) + std::abs(std::remainder(phi - beta, kTwoPi));
}

// Rounding must not add a turn: an arc a hair under a full turn is no arc, and a square that
// comes out a hair negative (a word whose straight part is empty) or a cosine a hair past 1 is
// the limit case, not "no solution". Otherwise a state on the last arc of a curve sees the rest
// of that arc as unreachable and gets a detour of a full turn, and a planner stepping along the
// curve never gets closer. miss() still checks that every word kept reaches the goal.
constexpr double kRounding = 1e-9;

double arc(double x) {
  const double v = mod2pi(x);
  return v > kTwoPi - kRounding ? 0.0 : v;
}

double root(double square) { return std::sqrt(std::max(square, 0.0)); }

// The candidate words (Shkel & Lumelsky 2001; LaValle, Planning Algorithms 15.3.1), each
// written as (t, p, q) in turning radii; words with no real solution are skipped.
template <class Add>
void candidates(double d, double a, double b, Add add) {
  const double sa = std::sin(a), sb = std::sin(b), ca = std::cos(a), cb = std::cos(b);
  const double cab = std::cos(a - b);
  // A single arc (the goal on the circle through the start): LSL's and RSR's formulas split it
  // into two arcs at an ill-conditioned angle, one of which may round to a full turn.
  add(0, arc(b - a), 0.0, 0.0);
  add(1, arc(a - b), 0.0, 0.0);
  if (const double p2 = 2 + d * d - 2 * cab + 2 * d * (sa - sb); p2 >= -kRounding) {  // LSL
    const double th = std::atan2(cb - ca, d + sa - sb);
    add(0, arc(th - a), root(p2), arc(b - th));
  }
  if (const double p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa); p2 >= -kRounding) {  // RSR
    const double th = std::atan2(ca - cb, d - sa + sb);
    add(1, arc(a - th), root(p2), arc(th - b));
  }
  if (const double p2 = d * d - 2 + 2 * cab - 2 * d * (sa + sb); p2 >= -kRounding) {  // RSL
    const double p = root(p2);
    const double th = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
    add(2, arc(a - th), p, arc(b - th));
  }
  if (const double p2 = d * d - 2 + 2 * cab + 2 * d * (sa + sb); p2 >= -kRounding) {  // LSR
    const double p = root(p2);
    const double th = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
    add(3, arc(th - a), p, arc(th - b));
  }
  if (const double c = (6 - d * d + 2 * cab + 2 * d * (sa - sb)) / 8;
      std::abs(c) <= 1 + kRounding) {  // RLR
    const double th = std::atan2(ca - cb, d - sa + sb);
    const double p0 = std::acos(std::clamp(c, -1.0, 1.0));
    for (const double p : {p0, kTwoPi - p0}) {
      const double t = arc(a - th + p / 2);
      add(4, t, p, arc(a - b - t + p));
    }
  }
  if (const double c = (6 - d * d + 2 * cab + 2 * d * (sb - sa)) / 8;
      std::abs(c) <= 1 + kRounding) {  // LRL
    const double th = std::atan2(cb - ca, d + sa - sb);
    const double p0 = std::acos(std::clamp(c, -1.0, 1.0));
    for (const double p : {p0, kTwoPi - p0}) {
      const double t = arc(th - a + p / 2);
      add(5, t, p, arc(b - a - t + p));
    }
  }
}

}  // namespace

DubinsWord shortest_dubins_word(double d, double alpha, double beta) {
  DubinsWord best;
  if (d < kReach && std::abs(std::remainder(alpha - beta, kTwoPi)) < kReach) {
    best.type = 0;  // already there
    return best;
  }
  // The shortest word that reaches the goal; should rounding keep every word off it, the one
  // that comes closest.
  DubinsWord closest;
  double closest_miss = INFINITY;
  candidates(d, alpha, beta, [&](int type, double t, double p, double q) {
    const DubinsWord word{type, {t, p, q}};
    if (!std::isfinite(word.length())) return;
    const double m = miss(type, word.lengths, d, alpha, beta);
    if (m < closest_miss) {
      closest_miss = m;
      closest = word;
    }
    if (m < kReach && (best.type < 0 || word.length() < best.length())) best = word;
  });
  return best.type >= 0 ? best : closest;
}

ob::DubinsStateSpace::DubinsPath SafeDubinsStateSpace::curve(const ob::State* from,
                                                             const ob::State* to) const {
  const auto* a = from->as<StateType>();
  const auto* b = to->as<StateType>();
  const double dx = b->getX() - a->getX();
  const double dy = b->getY() - a->getY();
  const double d = std::hypot(dx, dy) / rho_;
  const double th = std::atan2(dy, dx);
  const auto word = shortest_dubins_word(d, mod2pi(a->getYaw() - th), mod2pi(b->getYaw() - th));
  if (word.type < 0) return {};  // unreachable: the default path is infinitely long
  return {dubinsPathType[word.type], word.lengths[0], word.lengths[1], word.lengths[2]};
}

double SafeDubinsStateSpace::distance(const ob::State* a, const ob::State* b) const {
  return rho_ * curve(a, b).length();
}

void SafeDubinsStateSpace::interpolate(const ob::State* from, const ob::State* to, double t,
                                       ob::State* state) const {
  bool first_time = true;
  DubinsPath path;
  interpolate(from, to, t, first_time, path, state);
}

void SafeDubinsStateSpace::interpolate(const ob::State* from, const ob::State* to, double t,
                                       bool& first_time, DubinsPath& path, ob::State* state) const {
  if (first_time) {
    if (t >= 1.0) {
      copyState(state, to);
      return;
    }
    copyState(state, from);
    if (t <= 0.0) return;
    path = curve(from, to);
    first_time = false;
  }
  DubinsStateSpace::interpolate(from, path, t, state);
}

}  // namespace porthos::planning
