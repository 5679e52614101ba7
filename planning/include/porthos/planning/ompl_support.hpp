#pragma once
// Process-wide OMPL settings, kept in one place.
//
// Seeds: OMPL seeds every random number generator it creates from one global seed generator, so a
// seeded run is only reproducible when no other planner creates generators meanwhile. A seeded
// run therefore holds the lock exclusively; unseeded runs share it and run in parallel.

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <variant>

namespace porthos::planning {

class OmplRun {
 public:
  explicit OmplRun(std::optional<std::uint64_t> seed);

 private:
  std::variant<std::shared_lock<std::shared_mutex>, std::unique_lock<std::shared_mutex>> lock_;
};

// Where OMPL's warnings and errors go (info and debug are dropped). Default: stderr.
void set_ompl_log_sink(std::function<void(bool error, const std::string& message)> sink);

}  // namespace porthos::planning
