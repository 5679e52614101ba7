#include "porthos/planning/ompl_support.hpp"

#include <chrono>
#include <condition_variable>
#include <iostream>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace porthos::planning {

namespace {

// Who runs OMPL now: several unseeded runs, or one seeded run.
struct RunState {
  std::mutex mutex;
  std::condition_variable changed;
  int shared = 0;
  bool exclusive = false;
  int exclusive_waiting = 0;
};

RunState& runs() {
  static RunState state;
  return state;
}

std::mutex& sink_mutex() {
  static std::mutex mutex;
  return mutex;
}

std::function<void(bool, const std::string&)>& sink() {
  static std::function<void(bool, const std::string&)> current = [](bool error,
                                                                    const std::string& message) {
    std::cerr << (error ? "ompl error: " : "ompl warning: ") << message << "\n";
  };
  return current;
}

class Handler : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char*, int) override {
    if (level < ompl::msg::LOG_WARN) return;
    // Re-seeding is how seeded runs work here (under an exclusive lock): not an error.
    if (text.find("Random number generation already started") != std::string::npos) return;
    std::lock_guard lock(sink_mutex());
    sink()(level >= ompl::msg::LOG_ERROR, text);
  }
};

void install_handler() {
  static Handler handler;
  static std::once_flag once;
  std::call_once(once, [] {
    ompl::msg::useOutputHandler(&handler);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  });
}

}  // namespace

OmplRun::OmplRun(std::optional<std::uint64_t> seed, const std::function<bool()>& cancelled)
    : exclusive_(seed.has_value()) {
  install_handler();
  auto& state = runs();
  std::unique_lock lock(state.mutex);
  const auto free = [&] {
    return exclusive_ ? !state.exclusive && state.shared == 0
                      : !state.exclusive && state.exclusive_waiting == 0;
  };
  if (exclusive_) ++state.exclusive_waiting;
  while (!free()) {
    if (cancelled && cancelled()) break;
    state.changed.wait_for(lock, std::chrono::milliseconds(10));
  }
  if (exclusive_) --state.exclusive_waiting;
  if (!free()) {
    state.changed.notify_all();
    return;  // cancelled while it waited
  }
  acquired_ = true;
  if (exclusive_) {
    state.exclusive = true;
    // OMPL refuses seed 0; keep every caller seed distinct from it.
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(*seed % 0xFFFFFFF0ULL) + 1);
  } else {
    ++state.shared;
  }
}

OmplRun::~OmplRun() {
  if (!acquired_) return;
  auto& state = runs();
  {
    std::lock_guard lock(state.mutex);
    if (exclusive_) {
      state.exclusive = false;
    } else {
      --state.shared;
    }
  }
  state.changed.notify_all();
}

void set_ompl_log_sink(std::function<void(bool, const std::string&)> new_sink) {
  install_handler();
  std::lock_guard lock(sink_mutex());
  sink() = std::move(new_sink);
}

}  // namespace porthos::planning
