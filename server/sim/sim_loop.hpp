#pragma once
// The simulation thread. It owns the Simulation (and so its mjData), steps it at the model's fixed
// timestep paced to wall time (real time by default, a real-time factor, or as fast as possible),
// applies queued commands between steps, and publishes a StateSnapshot for readers.
//
// Every public method is thread-safe. Commands run on the simulation thread, in order; each
// answers once, through its reply, on the simulation thread (keep replies short), after the
// snapshot that shows the command's effect is published. Once stopping, commands are answered
// with Error unavailable.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>
#include <variant>

#include "porthos/common/error.hpp"
#include "porthos/common/result.hpp"
#include "sim/commands.hpp"
#include "sim/simulation.hpp"
#include "sim/snapshot.hpp"

namespace porthos::sim {

template <class T>
using Reply = std::function<void(Result<T>)>;

struct LoopOptions {
  std::optional<double> rtf = 1.0;  // empty: as fast as possible
  bool start_paused = false;
};

class SimLoop {
 public:
  SimLoop(model::ScenePtr scene, LoopOptions options);
  ~SimLoop();
  SimLoop(const SimLoop&) = delete;
  SimLoop& operator=(const SimLoop&) = delete;

  void start();
  // Stops the thread; commands still queued are answered with Error unavailable.
  void stop();

  // Runs `work` on the simulation thread between two steps; `reply` (may be empty) gets its value,
  // or the porthos::Error it threw.
  template <class Work, class T = std::invoke_result_t<Work&, Simulation&>>
  void call(Work work, std::type_identity_t<Reply<T>> reply);
  // Runs `work` on the simulation thread; nobody waits for it (errors are logged).
  void tell(std::function<void(Simulation&)> work);

  void pause(Reply<RunState> reply);
  void resume(Reply<RunState> reply);
  // Only while paused (Error not_paused otherwise); answers after the steps have run. At most
  // kMaxPendingSteps steps wait (Error queue_full beyond).
  void step(std::int64_t steps, Reply<StepReport> reply);
  void set_rate(std::optional<double> rtf, Reply<RateSetting> reply);
  // Continues the simulation on a rebuilt model of the world (objects added, attached, ...):
  // same-named joints keep their state; `placed` sets joints that are new (joint -> qpos).
  // Error arm_busy while the arm executes a trajectory.
  void replace_scene(model::ScenePtr scene, std::map<std::string, std::vector<double>> placed,
                     Reply<Done> reply);

  SnapshotPtr latest() const;
  model::ScenePtr scene() const;

 private:
  // Work for the simulation thread; returns what to run once the resulting state is published.
  using Deferred = std::function<void()>;
  struct Apply {
    std::function<Deferred(Simulation&)> work;
    std::function<void(const Error&)> fail;  // answers it when it never runs
  };
  struct Pause {
    Reply<RunState> reply;
  };
  struct Resume {
    Reply<RunState> reply;
  };
  struct Step {
    std::int64_t steps;
    Reply<StepReport> reply;
  };
  struct SetRate {
    std::optional<double> rtf;
    Reply<RateSetting> reply;
  };
  struct Replace {
    model::ScenePtr scene;
    std::map<std::string, std::vector<double>> placed;
    Reply<Done> reply;
  };
  using Command = std::variant<Apply, Pause, Resume, Step, SetRate, Replace>;
  using Clock = std::chrono::steady_clock;

  static void fail(Command& command, const Error& error);
  void post(Command command);
  void run();
  // Runs one command; returns what to answer once the resulting state is published.
  Deferred execute(Command& command);
  Deferred execute_replace(Replace& replace);
  void run_pending_steps();
  void run_paced();
  void wait_for_work(std::unique_lock<std::mutex>& lock);
  void reanchor();
  void publish();
  double measured_rtf(Clock::time_point now);

  mutable std::mutex scene_mutex_;
  model::ScenePtr scene_;
  std::unique_ptr<Simulation> simulation_;  // owned by the simulation thread once started

  mutable std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<Command> queue_;
  bool stopping_ = false;

  // Pacing state: simulation thread only.
  bool paused_ = false;
  std::optional<double> rtf_;
  Clock::time_point wall_anchor_;
  double sim_anchor_ = 0.0;
  std::deque<Step> pending_steps_;  // steps left, reply when done
  std::int64_t pending_step_count_ = 0;
  std::deque<std::pair<Clock::time_point, double>> rtf_samples_;
  Clock::time_point last_publish_;

  mutable std::mutex snapshot_mutex_;
  SnapshotPtr snapshot_;

  std::thread thread_;
};

template <class Work, class T>
void SimLoop::call(Work work, std::type_identity_t<Reply<T>> reply) {
  auto shared_reply = std::make_shared<Reply<T>>(std::move(reply));
  Apply apply;
  apply.work = [work = std::move(work), shared_reply](Simulation& simulation) mutable -> Deferred {
    std::optional<Result<T>> result;
    try {
      result.emplace(work(simulation));
    } catch (const Error& error) {
      result.emplace(error);
    } catch (const std::exception& error) {
      result.emplace(Error(ErrorCode::internal, error.what()));
    }
    if (!*shared_reply) return {};
    return [shared_reply, result = std::move(*result)]() mutable {
      (*shared_reply)(std::move(result));
    };
  };
  apply.fail = [shared_reply](const Error& error) {
    if (*shared_reply) (*shared_reply)(error);
  };
  post(std::move(apply));
}

}  // namespace porthos::sim
