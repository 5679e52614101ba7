#pragma once
// The simulation thread. It owns the Simulation (and so its mjData), steps it at the model's fixed
// timestep paced to wall time (real time by default, a real-time factor, or as fast as possible),
// applies queued commands between steps, and publishes a StateSnapshot for readers.
//
// Every public method is thread-safe. Commands run on the simulation thread, in order; their
// replies arrive through a callback, called once on the simulation thread (keep it short).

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
#include <variant>

#include <nlohmann/json.hpp>

#include "porthos/api/error.hpp"
#include "sim/simulation.hpp"
#include "sim/snapshot.hpp"

namespace porthos::sim {

struct CommandReply {
  std::optional<api::ApiError> error;
  nlohmann::json body = nlohmann::json::object();
};
using ReplyFn = std::function<void(CommandReply)>;
// Work done on the simulation thread between two steps; may throw api::ApiError.
using SimulationFn = std::function<nlohmann::json(Simulation&)>;

struct LoopOptions {
  std::optional<double> rtf = 1.0;  // empty: as fast as possible
  bool start_paused = false;
};

class SimLoop {
 public:
  SimLoop(ScenePtr scene, LoopOptions options);
  ~SimLoop();
  SimLoop(const SimLoop&) = delete;
  SimLoop& operator=(const SimLoop&) = delete;

  void start();
  // Stops the thread; commands still queued are answered with 503.
  void stop();

  void submit(SimulationFn work, ReplyFn done);
  void pause(ReplyFn done);
  void resume(ReplyFn done);
  // Only while paused (409 otherwise); answers after the steps have run.
  void step(std::int64_t steps, ReplyFn done);
  void set_rate(std::optional<double> rtf, ReplyFn done);
  // Continues the simulation on a rebuilt model of the world (objects added, attached, ...):
  // same-named joints keep their state; `placed` sets joints that are new (joint -> qpos).
  // 409 while the arm executes a trajectory.
  void replace_scene(ScenePtr scene, std::map<std::string, std::vector<double>> placed,
                     ReplyFn done);

  SnapshotPtr latest() const;
  ScenePtr scene() const;

 private:
  struct Apply { SimulationFn work; };
  struct Pause {};
  struct Resume {};
  struct Step { std::int64_t steps; };
  struct SetRate { std::optional<double> rtf; };
  struct Replace {
    ScenePtr scene;
    std::map<std::string, std::vector<double>> placed;
  };
  struct Command {
    std::variant<Apply, Pause, Resume, Step, SetRate, Replace> action;
    ReplyFn done;
  };
  using Clock = std::chrono::steady_clock;

  void post(Command command);
  void run();
  // Runs one command; returns its reply, to be sent once the resulting state is published.
  std::optional<std::pair<ReplyFn, CommandReply>> execute(Command& command);
  void run_pending_steps();
  void run_paced();
  void reanchor();
  void publish();
  double measured_rtf(Clock::time_point now);

  mutable std::mutex scene_mutex_;
  ScenePtr scene_;
  std::unique_ptr<Simulation> simulation_;  // touched only by the simulation thread once started

  mutable std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<Command> queue_;
  bool stopping_ = false;

  // Pacing state: simulation thread only.
  bool paused_ = false;
  std::optional<double> rtf_;
  Clock::time_point wall_anchor_;
  double sim_anchor_ = 0.0;
  std::deque<std::pair<std::int64_t, ReplyFn>> pending_steps_;  // steps left, reply when done
  std::deque<std::pair<Clock::time_point, double>> rtf_samples_;
  Clock::time_point last_publish_;

  mutable std::mutex snapshot_mutex_;
  SnapshotPtr snapshot_;

  std::thread thread_;
};

}  // namespace porthos::sim
