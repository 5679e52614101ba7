#include "sim/sim_loop.hpp"

#include <algorithm>
#include <vector>

#include <spdlog/spdlog.h>

#include "porthos/common/overloaded.hpp"
#include "porthos/common/thread_priority.hpp"
#include "sim/command_checks.hpp"

namespace porthos::sim {

namespace {

constexpr auto kPublishInterval = std::chrono::milliseconds(1);
constexpr auto kRtfWindow = std::chrono::seconds(1);
constexpr double kMaxCatchUp = 0.25;       // s of simulated time; beyond it the loop re-anchors
constexpr std::int64_t kStepChunk = 2000;  // steps between two looks at the command queue
constexpr auto kBurst = std::chrono::milliseconds(2);  // wall time per burst at rtf max

template <class T>
void answer(const Reply<T>& reply, Result<T> result) {
  if (reply) reply(std::move(result));
}

Error stopping_error() { return Error(ErrorCode::unavailable, "server is stopping"); }

}  // namespace

SimLoop::SimLoop(model::ScenePtr scene, LoopOptions options)
    : scene_(scene),
      simulation_(std::make_unique<Simulation>(std::move(scene))),
      paused_(options.start_paused),
      rtf_(options.rtf) {
  reanchor();
  publish();
}

SimLoop::~SimLoop() { stop(); }

void SimLoop::start() {
  if (thread_.joinable()) return;
  thread_ = std::thread([this] { run(); });
}

void SimLoop::fail(Command& command, const Error& error) {
  std::visit(Overloaded{
                 [&](Apply& c) {
                   if (c.fail) c.fail(error);
                 },
                 [&](Pause& c) { answer(c.reply, Result<RunState>(error)); },
                 [&](Resume& c) { answer(c.reply, Result<RunState>(error)); },
                 [&](Step& c) { answer(c.reply, Result<StepReport>(error)); },
                 [&](SetRate& c) { answer(c.reply, Result<RateSetting>(error)); },
                 [&](Replace& c) { answer(c.reply, Result<Done>(error)); },
             },
             command);
}

void SimLoop::stop() {
  {
    std::lock_guard lock(queue_mutex_);
    stopping_ = true;
  }
  queue_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::deque<Command> leftover;
  {
    std::lock_guard lock(queue_mutex_);
    leftover.swap(queue_);
  }
  for (auto& command : leftover) fail(command, stopping_error());
  for (auto& step : pending_steps_) answer(step.reply, Result<StepReport>(stopping_error()));
  pending_steps_.clear();
  pending_step_count_ = 0;
}

void SimLoop::post(Command command) {
  {
    std::lock_guard lock(queue_mutex_);
    if (!stopping_) {
      queue_.push_back(std::move(command));
      queue_cv_.notify_one();
      return;
    }
  }
  fail(command, stopping_error());
}

void SimLoop::tell(std::function<void(Simulation&)> work) {
  call(
      [work = std::move(work)](Simulation& simulation) {
        work(simulation);
        return Done{};
      },
      [](const Result<Done>& result) {
        if (!result.ok()) spdlog::warn("simulation command failed: {}", result.error().what());
      });
}

void SimLoop::pause(Reply<RunState> reply) { post(Pause{std::move(reply)}); }
void SimLoop::resume(Reply<RunState> reply) { post(Resume{std::move(reply)}); }
void SimLoop::step(std::int64_t steps, Reply<StepReport> reply) {
  post(Step{steps, std::move(reply)});
}
void SimLoop::set_rate(std::optional<double> rtf, Reply<RateSetting> reply) {
  post(SetRate{rtf, std::move(reply)});
}
void SimLoop::replace_scene(model::ScenePtr scene,
                            std::map<std::string, std::vector<double>> placed, Reply<Done> reply) {
  post(Replace{std::move(scene), std::move(placed), std::move(reply)});
}

model::ScenePtr SimLoop::scene() const {
  std::lock_guard lock(scene_mutex_);
  return scene_;
}

SnapshotPtr SimLoop::latest() const {
  std::lock_guard lock(snapshot_mutex_);
  return snapshot_;
}

void SimLoop::reanchor() {
  wall_anchor_ = Clock::now();
  sim_anchor_ = simulation_->time();
  rtf_samples_.clear();
}

double SimLoop::measured_rtf(Clock::time_point now) {
  if (paused_ && pending_steps_.empty()) {
    rtf_samples_.clear();
    return 0.0;
  }
  rtf_samples_.emplace_back(now, simulation_->time());
  while (rtf_samples_.size() > 2 && now - rtf_samples_.front().first > kRtfWindow) {
    rtf_samples_.pop_front();
  }
  const auto& [wall0, sim0] = rtf_samples_.front();
  const double wall = std::chrono::duration<double>(now - wall0).count();
  return wall > 0.0 ? (simulation_->time() - sim0) / wall : 0.0;
}

void SimLoop::publish() {
  auto snapshot = std::make_shared<StateSnapshot>();
  simulation_->fill_snapshot(*snapshot);
  const auto now = Clock::now();
  snapshot->real_time_factor = measured_rtf(now);
  snapshot->requested_rtf = rtf_;
  snapshot->paused = paused_;
  last_publish_ = now;
  std::lock_guard lock(snapshot_mutex_);
  snapshot_ = std::move(snapshot);
}

SimLoop::Deferred SimLoop::execute_replace(Replace& replace) {
  if (simulation_->arm_executing()) {
    return [reply = std::move(replace.reply)] {
      answer(reply, Result<Done>(Error(
                        ErrorCode::arm_busy,
                        "the arm is executing a trajectory; the world changes when it is done")));
    };
  }
  auto base_execution = simulation_->release_base_execution();
  simulation_ = Simulation::continuing(replace.scene, *simulation_, replace.placed);
  if (base_execution) simulation_->start_base_execution(std::move(base_execution));
  {
    std::lock_guard lock(scene_mutex_);
    scene_ = replace.scene;
  }
  return [reply = std::move(replace.reply)] { answer(reply, Result<Done>(Done{})); };
}

SimLoop::Deferred SimLoop::execute(Command& command) {
  return std::visit(
      Overloaded{
          [&](Apply& apply) -> Deferred { return apply.work(*simulation_); },
          [&](Pause& pause) -> Deferred {
            paused_ = true;
            return [reply = std::move(pause.reply)] { answer(reply, Result<RunState>({true})); };
          },
          [&](Resume& resume) -> Deferred {
            paused_ = false;
            reanchor();
            return [reply = std::move(resume.reply)] { answer(reply, Result<RunState>({false})); };
          },
          [&](Step& step) -> Deferred {
            if (!paused_) {
              return [reply = std::move(step.reply)] {
                answer(reply, Result<StepReport>(Error(
                                  ErrorCode::not_paused,
                                  "stepping needs a paused simulation (POST /v1/sim/pause)")));
              };
            }
            if (pending_step_count_ + step.steps > kMaxPendingSteps) {
              return [reply = std::move(step.reply)] {
                answer(reply, Result<StepReport>(
                                  Error(ErrorCode::queue_full,
                                        "too many steps are waiting to run (at most " +
                                            std::to_string(kMaxPendingSteps) + "); retry later")));
              };
            }
            pending_step_count_ += step.steps;
            pending_steps_.push_back(std::move(step));
            return {};  // answered when the steps have run
          },
          [&](SetRate& rate) -> Deferred {
            rtf_ = rate.rtf;
            reanchor();
            return [reply = std::move(rate.reply), rtf = rtf_] {
              answer(reply, Result<RateSetting>({rtf}));
            };
          },
          [&](Replace& replace) -> Deferred { return execute_replace(replace); },
      },
      command);
}

void SimLoop::run_pending_steps() {
  auto& step = pending_steps_.front();
  const std::int64_t chunk = std::min(step.steps, kStepChunk);
  for (std::int64_t i = 0; i < chunk; ++i) simulation_->step();
  step.steps -= chunk;
  pending_step_count_ -= chunk;
  if (step.steps > 0) return;
  Reply<StepReport> reply = std::move(step.reply);
  pending_steps_.pop_front();
  publish();
  answer(reply, Result<StepReport>({simulation_->time(), simulation_->step_count()}));
}

void SimLoop::run_paced() {
  const double dt = simulation_->timestep();
  const auto now = Clock::now();
  if (!rtf_) {
    const auto until = now + kBurst;
    do {
      for (int i = 0; i < 16; ++i) simulation_->step();
    } while (Clock::now() < until);
    publish();
    return;
  }
  const double elapsed = std::chrono::duration<double>(now - wall_anchor_).count();
  const double target = sim_anchor_ + *rtf_ * elapsed;
  if (target - simulation_->time() > kMaxCatchUp) {
    spdlog::warn("simulation fell {:.3f} s behind wall time; re-anchoring",
                 target - simulation_->time());
    reanchor();
    return;
  }
  bool stepped = false;
  while (simulation_->time() + 0.5 * dt <= target) {
    simulation_->step();
    stepped = true;
  }
  if (stepped && Clock::now() - last_publish_ >= kPublishInterval) publish();
}

// Sleeps until a command arrives or, when running paced, the next step is due.
void SimLoop::wait_for_work(std::unique_lock<std::mutex>& lock) {
  if (!queue_.empty() || stopping_) return;
  const auto wake = [&] { return !queue_.empty() || stopping_; };
  if (paused_ && pending_steps_.empty()) {
    queue_cv_.wait(lock, wake);
  } else if (rtf_ && pending_steps_.empty()) {
    const double dt = simulation_->timestep();
    const double next = (simulation_->time() + dt - sim_anchor_) / *rtf_;
    const auto due = wall_anchor_ + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(next));
    queue_cv_.wait_until(lock, due, wake);
  }
}

void SimLoop::run() {
  if (!prioritize_this_thread(ThreadRole::simulation)) {
    spdlog::debug("simulation thread at the default priority (a lower nice needs CAP_SYS_NICE)");
  }
  std::deque<Command> batch;
  while (true) {
    {
      std::unique_lock lock(queue_mutex_);
      wait_for_work(lock);
      if (stopping_) return;
      batch.swap(queue_);
    }
    if (!batch.empty()) {
      const double time_before = simulation_->time();
      std::vector<Deferred> replies;
      for (auto& command : batch) {
        if (auto reply = execute(command)) replies.push_back(std::move(reply));
      }
      batch.clear();
      if (simulation_->time() != time_before) reanchor();  // a reset moved the clock
      // Publish first: a client that got its reply must see the state it produced.
      publish();
      for (auto& reply : replies) reply();
    }
    if (!pending_steps_.empty()) {
      run_pending_steps();
    } else if (!paused_) {
      run_paced();
    }
  }
}

}  // namespace porthos::sim
