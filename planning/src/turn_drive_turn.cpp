#include "turn_drive_turn.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace porthos::planning {

namespace {

double wrap(double angle) { return std::remainder(angle, 2.0 * std::numbers::pi); }

// Below this the two poses share a position: a turn only (the drive's direction is undefined).
constexpr double kSamePosition = 1e-9;  // m

}  // namespace

TurnDriveTurn turn_drive_turn(const Pose2D& from, const Pose2D& to) {
  const double dx = to.x - from.x;
  const double dy = to.y - from.y;
  const double d = std::hypot(dx, dy);
  if (d < kSamePosition) return {wrap(to.theta - from.theta), 0.0, 0.0};
  const double ahead = std::atan2(dy, dx);
  const TurnDriveTurn forwards{wrap(ahead - from.theta), d, wrap(to.theta - ahead)};
  const double behind = ahead + std::numbers::pi;
  const TurnDriveTurn backwards{wrap(behind - from.theta), -d, wrap(to.theta - behind)};
  const auto turning = [](const TurnDriveTurn& m) {
    return std::abs(m.first_turn) + std::abs(m.second_turn);
  };
  return turning(backwards) < turning(forwards) ? backwards : forwards;
}

double TurnDriveTurn::length(double turn_weight) const {
  return std::abs(drive) + turn_weight * (std::abs(first_turn) + std::abs(second_turn));
}

Pose2D TurnDriveTurn::at(const Pose2D& from, double fraction, double turn_weight) const {
  const double total = length(turn_weight);
  if (total <= 0.0) return from;
  double s = std::clamp(fraction, 0.0, 1.0) * total;
  const double first = turn_weight * std::abs(first_turn);
  const double heading = from.theta + first_turn;
  if (s <= first && first > 0.0) return {from.x, from.y, wrap(from.theta + first_turn * s / first)};
  s -= first;
  const double driven = std::min(s, std::abs(drive));
  const double along = drive < 0.0 ? -driven : driven;
  Pose2D out{from.x + along * std::cos(heading), from.y + along * std::sin(heading), wrap(heading)};
  s -= driven;
  const double second = turn_weight * std::abs(second_turn);
  if (s > 0.0 && second > 0.0) out.theta = wrap(heading + second_turn * std::min(1.0, s / second));
  return out;
}

}  // namespace porthos::planning
