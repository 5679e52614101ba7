#pragma once
// The allowed-collision matrix over the robot's links: pairs whose contact is never checked.
// Computed as MoveIt's setup assistant does: adjacent links, and pairs found always or never in
// contact over many random configurations; "never" only for pairs that also kept a margin.

#include <cstdint>
#include <string>
#include <vector>

namespace porthos::planning {

class RobotModel;

class AllowedCollisionMatrix {
 public:
  enum class Reason : std::uint8_t { none, adjacent, always, never, user };

  explicit AllowedCollisionMatrix(std::size_t links = 0);

  bool allowed(int a, int b) const { return reason(a, b) != Reason::none; }
  Reason reason(int a, int b) const { return reasons_[index(a, b)]; }
  void allow(int a, int b, Reason why);
  std::size_t size() const { return links_; }
  std::size_t count(Reason why) const;

 private:
  std::size_t index(int a, int b) const { return static_cast<std::size_t>(a) * links_ + b; }
  std::size_t links_;
  std::vector<Reason> reasons_;
};

const char* to_string(AllowedCollisionMatrix::Reason reason);

struct AcmOptions {
  int samples = 20000;
  double always_fraction = 0.95;  // in contact in at least this share of samples: always
  // Never in contact over the samples, and never closer than this: never (checked no more).
  double never_margin = 0.05;  // m
  std::uint64_t seed = 42;
};

// Random configurations of every bounded variable (wheels at 0); contacts counted without padding.
AllowedCollisionMatrix compute_acm(const RobotModel& robot, const AcmOptions& options = {});

}  // namespace porthos::planning
