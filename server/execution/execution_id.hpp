#pragma once
// Names one execution (of the arm or the base) across threads, so that a late cancel or abort
// reaches the execution it was meant for and never the next one.

#include <atomic>
#include <cstdint>

namespace porthos::execution {

enum class ExecutionId : std::uint64_t {};

// A fresh id, unique in the process.
inline ExecutionId next_execution_id() {
  static std::atomic<std::uint64_t> counter{1};
  return ExecutionId{counter.fetch_add(1)};
}

}  // namespace porthos::execution
