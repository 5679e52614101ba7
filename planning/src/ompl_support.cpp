#include "porthos/planning/ompl_support.hpp"

#include <iostream>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace porthos::planning {

namespace {

std::shared_mutex& seed_mutex() {
  static std::shared_mutex mutex;
  return mutex;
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

OmplRun::OmplRun(std::optional<std::uint64_t> seed) {
  install_handler();
  if (seed) {
    lock_ = std::unique_lock<std::shared_mutex>(seed_mutex());
    // OMPL refuses seed 0; keep every caller seed distinct from it.
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(*seed % 0xFFFFFFF0ULL) + 1);
  } else {
    lock_ = std::shared_lock<std::shared_mutex>(seed_mutex());
  }
}

void set_ompl_log_sink(std::function<void(bool, const std::string&)> new_sink) {
  install_handler();
  std::lock_guard lock(sink_mutex());
  sink() = std::move(new_sink);
}

}  // namespace porthos::planning
