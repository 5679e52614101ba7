#include "porthos/planning/acm.hpp"

#include <algorithm>
#include <random>
#include <thread>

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

namespace {

// True when no joint variable lies on the tree path between links a and b: they move together.
bool rigidly_connected(const RobotModel& robot, int a, int b) {
  const auto& links = robot.links();
  std::vector<int> up_a;
  for (int l = a; l >= 0; l = links[l].parent) up_a.push_back(l);
  int common = b;
  while (std::find(up_a.begin(), up_a.end(), common) == up_a.end()) common = links[common].parent;
  for (int l : {a, b}) {
    for (; l != common; l = links[l].parent) {
      if (links[l].variable >= 0) return false;
    }
  }
  return true;
}

// Over random configurations: how often each pair of links touched, and whether it ever came
// within the margin. The samples are split in a fixed number of chunks, each with its own seeded
// generator and checker, run on the machine's cores: the answer does not depend on their number.
struct PairSamples {
  std::vector<int> contacts;  // n x n, upper triangle
  std::vector<bool> near;
};

PairSamples sample_chunk(const RobotModel& robot, const AcmOptions& options, int chunk,
                         int samples) {
  const std::size_t n = robot.links().size();
  auto scene = std::make_shared<PlanningScene>();
  scene->robot = std::shared_ptr<const RobotModel>(&robot, [](const RobotModel*) {});
  scene->current = robot.default_positions();
  auto everything = std::make_shared<AllowedCollisionMatrix>(n);  // nothing allowed
  for (std::size_t i = 0; i < n; ++i) {
    everything->allow(i, i, AllowedCollisionMatrix::Reason::adjacent);
  }
  scene->acm = everything;
  CollisionOptions check_options;
  check_options.objects = false;
  check_options.octomap = false;
  check_options.padding = options.never_margin / 2;  // padded shapes meet within the margin
  CollisionChecker checker(scene, check_options);
  PairSamples out{std::vector<int>(n * n, 0), std::vector<bool>(n * n, false)};
  const auto key = [n](int a, int b) {
    return static_cast<std::size_t>(std::min(a, b)) * n + std::max(a, b);
  };
  std::mt19937_64 rng(options.seed + static_cast<std::uint64_t>(chunk));
  JointVector q = robot.default_positions();
  for (int s = 0; s < samples; ++s) {
    for (std::size_t v = 0; v < robot.variables().size(); ++v) {
      const auto& limits = robot.variables()[v].limits;
      if (!limits.bounded) continue;
      q[v] = std::uniform_real_distribution<double>(limits.lower, limits.upper)(rng);
    }
    for (const auto& contact : checker.contacts(q, 1000)) {
      const int a = robot.link_index(contact.first);
      const int b = robot.link_index(contact.second);
      if (a >= 0 && b >= 0) ++out.contacts[key(a, b)];
    }
    // Only pairs not yet seen close or touching can still turn out "never".
    const auto undecided = [&](int a, int b) {
      return !out.near[key(a, b)] && out.contacts[key(a, b)] == 0;
    };
    for (const auto& [a, b] : checker.self_near(q, undecided)) out.near[key(a, b)] = true;
  }
  return out;
}

PairSamples sample_pairs(const RobotModel& robot, const AcmOptions& options) {
  constexpr int kChunks = 4;
  std::vector<PairSamples> parts(kChunks);
  std::vector<std::thread> threads;
  const int per_chunk = (options.samples + kChunks - 1) / kChunks;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  for (int first = 0; first < kChunks; first += static_cast<int>(cores)) {
    for (int c = first; c < std::min(kChunks, first + static_cast<int>(cores)); ++c) {
      threads.emplace_back([&, c] { parts[c] = sample_chunk(robot, options, c, per_chunk); });
    }
    for (auto& t : threads) t.join();
    threads.clear();
  }
  PairSamples total = parts.front();
  for (int c = 1; c < kChunks; ++c) {
    for (std::size_t k = 0; k < total.contacts.size(); ++k) {
      total.contacts[k] += parts[c].contacts[k];
      total.near[k] = total.near[k] || parts[c].near[k];
    }
  }
  return total;
}

}  // namespace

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

  const auto sampled = sample_pairs(robot, options);
  const auto& counts = sampled.contacts;
  const auto& near = sampled.near;
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      if (acm.allowed(static_cast<int>(a), static_cast<int>(b))) continue;
      if (links[a].shapes.empty() || links[b].shapes.empty()) continue;
      const int c = counts[a * n + b];
      // Parts that move together never change their distance: the samples tell for good.
      if (rigidly_connected(robot, static_cast<int>(a), static_cast<int>(b))) {
        acm.allow(a, b,
                  c == 0 ? AllowedCollisionMatrix::Reason::never
                         : AllowedCollisionMatrix::Reason::always);
        continue;
      }
      // "Never" only with room to spare: a pair that came within the margin in some sample may
      // touch in configurations the samples missed (rear wheels and link6 do).
      if (c == 0 && !near[a * n + b]) {
        acm.allow(a, b, AllowedCollisionMatrix::Reason::never);
      } else if (c >= options.always_fraction * options.samples) {
        acm.allow(a, b, AllowedCollisionMatrix::Reason::always);
      }
    }
  }
  return acm;
}

}  // namespace porthos::planning
