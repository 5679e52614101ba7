#pragma once
// Watches an executing base plan: a few times a second it re-checks the rest of the path against
// the world as it is now (objects added since planning, the latest OctoMap when the plan used
// it) in a pool thread, so the simulation thread never waits for collision checks. The first
// blocked pose is reported once through `blocked`; it stops when `finished` says so.

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include <boost/asio/any_io_executor.hpp>

#include "porthos/planning/base_planner.hpp"

namespace porthos::motion {

struct BasePathMonitorSetup {
  std::function<planning::PlanningScenePtr()> scene_now;
  std::shared_ptr<const planning::BasePlanResult> plan;
  std::shared_ptr<std::atomic<std::size_t>> path_index;  // where the execution is
  std::function<bool()> finished;
  std::function<void(const std::string& reason)> blocked;
  std::chrono::milliseconds period{200};
};

void start_base_path_monitor(const boost::asio::any_io_executor& executor,
                             BasePathMonitorSetup setup);

}  // namespace porthos::motion
