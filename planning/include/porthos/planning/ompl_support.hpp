#pragma once
// Process-wide OMPL settings, kept in one place.
//
// Seeds: OMPL seeds every random number generator it creates from one global seed generator, so a
// seeded run is only reproducible when no other planner creates generators meanwhile. A seeded
// run therefore holds the lock exclusively; unseeded runs share it and run in parallel.
//
// The lock is fair to seeded runs: once one waits, new unseeded runs wait behind it (glibc's
// shared_mutex favours readers, so a seeded run could otherwise wait forever), and a waiting
// run can be cancelled.

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

namespace porthos::planning {

class OmplRun {
 public:
  // Waits for its turn; `cancelled` is polled while it waits (then acquired() is false).
  explicit OmplRun(std::optional<std::uint64_t> seed, const std::function<bool()>& cancelled = {});
  ~OmplRun();
  OmplRun(const OmplRun&) = delete;
  OmplRun& operator=(const OmplRun&) = delete;

  bool acquired() const { return acquired_; }

 private:
  bool exclusive_ = false;
  bool acquired_ = false;
};

// Where OMPL's warnings and errors go (info and debug are dropped). Default: stderr.
void set_ompl_log_sink(std::function<void(bool error, const std::string& message)> sink);

}  // namespace porthos::planning
