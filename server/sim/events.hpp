#pragma once
// What happened to the simulation that a client should know about without having watched it:
// divergences survived, buffers that overflowed. A bounded log, published with every snapshot
// as an immutable list (copied only when it changes).

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

namespace porthos::sim {

struct SimEvent {
  std::uint64_t id = 0;  // 1, 2, ... since the start
  double sim_time = 0.0;
  std::string kind;  // "diverged", "overflow"
  std::string message;
};
using EventList = std::shared_ptr<const std::vector<SimEvent>>;

class EventLog {
 public:
  static constexpr std::size_t kKept = 100;

  void add(double sim_time, std::string kind, std::string message) {
    events_.push_back({++count_, sim_time, std::move(kind), std::move(message)});
    if (events_.size() > kKept) events_.pop_front();
    published_ = std::make_shared<const std::vector<SimEvent>>(events_.begin(), events_.end());
  }
  const EventList& list() const { return published_; }
  std::uint64_t count() const { return count_; }

 private:
  std::deque<SimEvent> events_;
  std::uint64_t count_ = 0;
  EventList published_ = std::make_shared<const std::vector<SimEvent>>();
};

}  // namespace porthos::sim
