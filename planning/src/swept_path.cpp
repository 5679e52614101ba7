#include "porthos/planning/swept_path.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace porthos::planning {

namespace {

// The farthest a shape reaches from its link's origin.
double extent(const Shape& shape) {
  const double offset = shape.origin.translation().norm();
  const auto& s = shape.size;
  switch (shape.type) {
    case Shape::Type::box:
      return offset + s.norm();
    case Shape::Type::cylinder:
      return offset + std::hypot(s.x(), s.y());
    case Shape::Type::capsule:
      return offset + s.x() + s.y();
    case Shape::Type::sphere:
      return offset + s.x();
    case Shape::Type::plane:
      return offset;
  }
  return offset;
}

// How far a link's frame can be from its parent's: the fixed offset plus, for a prismatic
// joint, its whole travel.
double link_offset(const RobotModel& robot, int link) {
  const auto& l = robot.links()[link];
  double offset = l.origin.translation().norm();
  if (l.joint_type == JointType::prismatic && l.variable >= 0) {
    const auto& limits = robot.variables()[l.variable].limits;
    offset += std::max(std::abs(limits.lower), std::abs(limits.upper));
  }
  return offset;
}

}  // namespace

TravelBound::TravelBound(const RobotModel& robot, const std::vector<int>& variables,
                         const std::vector<AttachedObject>& attached) {
  const auto& links = robot.links();
  std::vector<double> own(links.size(), 0.0);  // each link's farthest shape point from its frame
  for (std::size_t l = 0; l < links.size(); ++l) {
    for (const auto& shape : links[l].shapes) own[l] = std::max(own[l], extent(shape));
  }
  for (const auto& held : attached) {
    for (auto shape : held.shapes) {
      shape.origin = held.link_to_object * shape.origin;
      own[held.link] = std::max(own[held.link], extent(shape));
    }
  }
  for (int v : variables) {
    const int joint_link = robot.variables()[v].link;
    if (links[joint_link].joint_type == JointType::prismatic) {
      reach_.push_back(1.0);  // a slide moves everything after it by its own travel
      continue;
    }
    // Depth-first over the subtree: the distance from the joint's axis to each link's frame is
    // at most the offsets summed along the chain (parents come before children).
    std::vector<double> chain(links.size(), -1.0);
    chain[joint_link] = 0.0;
    double farthest = own[joint_link];
    for (std::size_t l = joint_link + 1; l < links.size(); ++l) {
      const int parent = links[l].parent;
      if (parent < 0 || chain[parent] < 0.0) continue;
      chain[l] = chain[parent] + link_offset(robot, static_cast<int>(l));
      farthest = std::max(farthest, chain[l] + own[l]);
    }
    reach_.push_back(farthest);
  }
}

double TravelBound::travel(const std::vector<double>& a, const std::vector<double>& b) const {
  return travel(a, b.data());
}

double TravelBound::travel(const std::vector<double>& a, const double* b) const {
  double total = 0.0;
  for (std::size_t k = 0; k < reach_.size(); ++k) total += std::abs(b[k] - a[k]) * reach_[k];
  return total;
}

namespace {

CollisionOptions padded(CollisionOptions options, double extra) {
  options.padding += extra;
  return options;
}

CollisionOptions world_only(CollisionOptions options) {
  options.padding = 0.0;
  options.self = false;
  return options;
}

}  // namespace

SweptPathChecker::SweptPathChecker(const PlanningScenePtr& scene, const CollisionOptions& options,
                                   const std::vector<int>& variables, JointVector full_start,
                                   std::vector<std::vector<double>> endpoints, double spacing)
    : variables_(variables),
      start_(std::move(full_start)),
      endpoints_(std::move(endpoints)),
      bound_(*scene->robot, variables, scene->attached),
      checker_(scene, padded(options, spacing / 2)),
      at_padding_(scene, options),
      distance_(scene, world_only(options)),
      spacing_(spacing) {
  for (int k = 1; k <= kFinerLevels; ++k) {
    const double level = spacing / 2 / (1 << k);
    finer_.push_back({level, std::make_unique<CollisionChecker>(scene, padded(options, level))});
  }
  for (const auto& end : endpoints_) endpoint_margins_.push_back(margin_level(full(end)));
}

JointVector SweptPathChecker::full(const std::vector<double>& values) const {
  JointVector q = start_;
  for (std::size_t k = 0; k < variables_.size(); ++k) q[variables_[k]] = values[k];
  return q;
}

double SweptPathChecker::endpoint_margin(const std::vector<double>& values) const {
  for (std::size_t k = 0; k < endpoints_.size(); ++k) {
    if (endpoints_[k] == values) return endpoint_margins_[k];
  }
  return -1.0;
}

double SweptPathChecker::margin_level(const JointVector& q) {
  if (checker_.valid(q)) return spacing_ / 2;
  for (auto& [level, checker] : finer_) {
    if (checker->valid(q)) return level;
  }
  return 0.0;
}

bool SweptPathChecker::clear_motion(const std::vector<double>& a, const std::vector<double>& b) {
  for (const auto& [from, to] : cleared_) {  // the final checks see the same segments again
    if (from == a && to == b) return true;
  }
  if (!check_motion(a, b)) return false;
  cleared_.emplace_back(a, b);
  return true;
}

bool SweptPathChecker::check_motion(const std::vector<double>& a, const std::vector<double>& b) {
  const double total = bound_.travel(a, b);
  if (total <= 0.0) return true;
  // Travel coordinates: [0, frontier] is known to keep the padding. `a` itself is (checked
  // before, or an endpoint, whose own margin covers a ball around it); so is the ball around
  // an endpoint `b`.
  const double a_margin = endpoint_margin(a);
  const double b_margin = endpoint_margin(b);
  double frontier = std::max(0.0, a_margin);
  const double goal = b_margin > 0.0 ? total - b_margin : total;
  // Conservative advancement only next to a start or goal (elsewhere the planner kept half a
  // spacing more than the padding, and a failed check means a motion too close to the world).
  const double reach = kNearEndSpacings * spacing_;
  const auto may_advance = [&](double s) {
    return (a_margin >= 0.0 && s < reach) || (b_margin >= 0.0 && s > total - reach);
  };
  std::vector<double> q(a.size());
  const auto at = [&](double s) {
    const double f = std::clamp(s / total, 0.0, 1.0);
    for (std::size_t j = 0; j < a.size(); ++j) q[j] = a[j] + (b[j] - a[j]) * f;
    return full(q);
  };
  int advances = 0;
  // Leaps: where boxes around the shapes prove the robot may move `free` from a configuration
  // keeping the padding (CollisionChecker::free_travel), that one evaluation covers 2 x free of
  // travel. Probes go as far ahead as the last leap reached; where the boxes prove too little,
  // the padded checks below take over for a few spacings.
  std::vector<double> rates(start_.size(), 0.0);  // m per m of travel, per variable
  for (std::size_t k = 0; k < a.size(); ++k) {
    rates[variables_[k]] = std::abs(b[k] - a[k]) * bound_.reach()[k] / total;
  }
  double stride = spacing_ / 2;
  double leap_from = 0.0;  // travel coordinate from which leaps are tried again
  while (frontier < goal) {
    if (frontier >= leap_from) {
      const double probe = std::min(frontier + stride, goal);
      const double free = at_padding_.free_travel(at(probe), rates, kLeapCap);
      if (free >= probe - frontier) {
        frontier = probe + free;
        stride = std::max(spacing_ / 2, free);
        continue;
      }
      if (stride > spacing_ / 2) {  // a probe nearer the frontier may still leap
        stride = spacing_ / 2;
        continue;
      }
      leap_from = frontier + kLeapPause * spacing_;
    }
    // Usually: one check half a spacing ahead, padded by half a spacing, covers a whole spacing.
    const double ahead = std::min(frontier + spacing_ / 2, goal);
    if (checker_.valid(at(ahead))) {
      frontier = ahead + spacing_ / 2;
      continue;
    }
    // Close to the world: conservative advancement by finer steps, each checked with the robot
    // padded by half its length (so it covers its whole length), for as long as one passes.
    if (!may_advance(frontier) || ++advances > kMaximumAdvances) return false;
    bool advanced = false;
    for (auto& [level, checker] : finer_) {
      if (checker->valid(at(frontier + level))) {
        frontier += 2 * level;
        advanced = true;
        break;
      }
    }
    if (!advanced) return false;
  }
  return true;
}

std::size_t SweptPathChecker::checks() const {
  std::size_t total = checker_.checks() + at_padding_.checks();
  for (const auto& level : finer_) total += level.checker->checks();
  return total;
}

bool SweptPathChecker::clear_path(const std::vector<std::vector<double>>& path) {
  if (path.empty()) return false;
  if (endpoint_margin(path.front()) < 0.0 && !at_padding_.valid(full(path.front()))) return false;
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (!clear_motion(path[i - 1], path[i])) return false;
  }
  return true;
}

double SweptPathChecker::min_clearance(const std::vector<std::vector<double>>& path, int samples) {
  if (path.empty()) return 0.0;
  // Spread the samples by travel along the path.
  std::vector<double> at{0.0};
  for (std::size_t i = 1; i < path.size(); ++i) {
    at.push_back(at.back() + bound_.travel(path[i - 1], path[i]));
  }
  double best = std::numeric_limits<double>::infinity();
  std::size_t segment = 1;
  for (int s = 0; s < samples; ++s) {
    const double want = at.back() * s / std::max(1, samples - 1);
    while (segment + 1 < path.size() && at[segment] < want) ++segment;
    const double span = path.size() > 1 ? at[segment] - at[segment - 1] : 0.0;
    const double f = span > 0.0 ? std::clamp((want - at[segment - 1]) / span, 0.0, 1.0) : 1.0;
    std::vector<double> q(path.front().size());
    const auto& a = path[path.size() > 1 ? segment - 1 : 0];
    const auto& b = path[path.size() > 1 ? segment : 0];
    for (std::size_t j = 0; j < q.size(); ++j) q[j] = a[j] + (b[j] - a[j]) * f;
    best = std::min(best, distance_.clearance(full(q)).distance);
  }
  return best;
}

}  // namespace porthos::planning
