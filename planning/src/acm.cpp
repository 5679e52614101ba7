#include "porthos/planning/acm.hpp"

#include <random>

#include "porthos/planning/collision_checker.hpp"

namespace porthos::planning {

AllowedCollisionMatrix::AllowedCollisionMatrix(std::size_t links)
    : links_(links), reasons_(links * links, Reason::none) {}

void AllowedCollisionMatrix::allow(int a, int b, Reason why) {
  reasons_[index(a, b)] = why;
  reasons_[index(b, a)] = why;
}

std::size_t AllowedCollisionMatrix::count(Reason why) const {
  std::size_t n = 0;
  for (std::size_t a = 0; a < links_; ++a) {
    for (std::size_t b = a + 1; b < links_; ++b) n += reasons_[a * links_ + b] == why;
  }
  return n;
}

const char* to_string(AllowedCollisionMatrix::Reason reason) {
  switch (reason) {
    case AllowedCollisionMatrix::Reason::none:
      return "none";
    case AllowedCollisionMatrix::Reason::adjacent:
      return "adjacent";
    case AllowedCollisionMatrix::Reason::always:
      return "always";
    case AllowedCollisionMatrix::Reason::never:
      return "never";
    case AllowedCollisionMatrix::Reason::user:
      return "user";
  }
  return "none";
}

AllowedCollisionMatrix compute_acm(const RobotModel& robot, const AcmOptions& options) {
  const auto& links = robot.links();
  const std::size_t n = links.size();
  AllowedCollisionMatrix acm(n);
  for (std::size_t i = 0; i < n; ++i) {
    acm.allow(static_cast<int>(i), static_cast<int>(i), AllowedCollisionMatrix::Reason::adjacent);
    if (links[i].parent >= 0) {
      acm.allow(static_cast<int>(i), links[i].parent, AllowedCollisionMatrix::Reason::adjacent);
    }
  }

  // Count pairwise contacts over random configurations with a checker that sees only the robot.
  auto scene = std::make_shared<PlanningScene>();
  scene->robot = std::shared_ptr<const RobotModel>(&robot, [](const RobotModel*) {});
  scene->current = robot.default_positions();
  auto everything = std::make_shared<AllowedCollisionMatrix>(n);  // nothing allowed
  for (std::size_t i = 0; i < n; ++i)
    everything->allow(i, i, AllowedCollisionMatrix::Reason::adjacent);
  scene->acm = everything;
  CollisionOptions check_options;
  check_options.objects = false;
  check_options.octomap = false;
  CollisionChecker checker(scene, check_options);

  std::vector<int> counts(n * n, 0);
  std::mt19937_64 rng(options.seed);
  JointVector q = robot.default_positions();
  for (int s = 0; s < options.samples; ++s) {
    for (std::size_t v = 0; v < robot.variables().size(); ++v) {
      const auto& limits = robot.variables()[v].limits;
      if (!limits.bounded) continue;
      q[v] = std::uniform_real_distribution<double>(limits.lower, limits.upper)(rng);
    }
    for (const auto& contact : checker.contacts(q, 1000)) {
      const int a = robot.link_index(contact.first);
      const int b = robot.link_index(contact.second);
      if (a >= 0 && b >= 0) ++counts[std::min(a, b) * n + std::max(a, b)];
    }
  }
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      if (acm.allowed(static_cast<int>(a), static_cast<int>(b))) continue;
      if (links[a].shapes.empty() || links[b].shapes.empty()) continue;
      const int c = counts[a * n + b];
      if (c == 0) {
        acm.allow(a, b, AllowedCollisionMatrix::Reason::never);
      } else if (c >= options.always_fraction * options.samples) {
        acm.allow(a, b, AllowedCollisionMatrix::Reason::always);
      }
    }
  }
  return acm;
}

}  // namespace porthos::planning
