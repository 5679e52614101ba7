#include "sim/sim_loop.hpp"

#include <algorithm>
#include <vector>

#include <spdlog/spdlog.h>

namespace porthos::sim {

namespace {

constexpr auto kPublishInterval = std::chrono::milliseconds(1);
constexpr auto kRtfWindow = std::chrono::seconds(1);
constexpr double kMaxCatchUp = 0.25;         // s of simulated time; beyond it the loop re-anchors
constexpr std::int64_t kStepChunk = 2000;     // steps between two looks at the command queue
constexpr auto kBurst = std::chrono::milliseconds(2);  // wall time per burst at rtf max

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

void reply_error(const ReplyFn& done, api::ApiError error) {
  if (done) done(CommandReply{std::move(error), {}});
}

}  // namespace

SimLoop::SimLoop(ScenePtr scene, LoopOptions options)
    : scene_(scene), simulation_(std::make_unique<Simulation>(std::move(scene))),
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
  for (auto& command : leftover) reply_error(command.done, api::unavailable("server is stopping"));
  for (auto& [steps, done] : pending_steps_) reply_error(done, api::unavailable("server is stopping"));
  pending_steps_.clear();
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
  reply_error(command.done, api::unavailable("server is stopping"));
}

void SimLoop::submit(SimulationFn work, ReplyFn done) {
  post({Apply{std::move(work)}, std::move(done)});
}
void SimLoop::pause(ReplyFn done) { post({Pause{}, std::move(done)}); }
void SimLoop::resume(ReplyFn done) { post({Resume{}, std::move(done)}); }
void SimLoop::step(std::int64_t steps, ReplyFn done) { post({Step{steps}, std::move(done)}); }
void SimLoop::set_rate(std::optional<double> rtf, ReplyFn done) {
  post({SetRate{rtf}, std::move(done)});
}
void SimLoop::replace_scene(ScenePtr scene, std::map<std::string, std::vector<double>> placed,
                            ReplyFn done) {
  post({Replace{std::move(scene), std::move(placed)}, std::move(done)});
}

ScenePtr SimLoop::scene() const {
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

std::optional<std::pair<ReplyFn, CommandReply>> SimLoop::execute(Command& command) {
  CommandReply reply;
  std::visit(
      Overloaded{
          [&](Apply& apply) {
            try {
              reply.body = apply.work(*simulation_);
            } catch (const api::ApiError& error) {
              reply.error = error;
            } catch (const std::exception& error) {
              spdlog::error("command failed on the simulation thread: {}", error.what());
              reply.error = api::internal_error(error.what());
            }
          },
          [&](Pause&) {
            paused_ = true;
            reply.body = {{"paused", true}};
          },
          [&](Resume&) {
            paused_ = false;
            reanchor();
            reply.body = {{"paused", false}};
          },
          [&](Step& step) {
            if (!paused_) {
              reply.error = api::conflict("stepping needs a paused simulation (POST /v1/sim/pause)",
                                          "not_paused");
              return;
            }
            pending_steps_.emplace_back(step.steps, std::move(command.done));
            command.done = nullptr;  // answered when the steps have run
          },
          [&](SetRate& rate) {
            rtf_ = rate.rtf;
            reanchor();
            reply.body = {{"rtf", rtf_ ? nlohmann::json(*rtf_) : nlohmann::json("max")}};
          },
          [&](Replace& replace) {
            if (simulation_->arm_executing()) {
              reply.error = api::conflict(
                  "the arm is executing a trajectory; the world changes when it is done",
                  "arm_busy");
              return;
            }
            auto base_execution = simulation_->release_base_execution();
            simulation_ = Simulation::continuing(replace.scene, *simulation_, replace.placed);
            if (base_execution) simulation_->start_base_execution(std::move(base_execution));
            std::lock_guard lock(scene_mutex_);
            scene_ = replace.scene;
          },
      },
      command.action);
  if (!command.done) return std::nullopt;
  return std::make_pair(std::move(command.done), std::move(reply));
}

void SimLoop::run_pending_steps() {
  auto& [left, done] = pending_steps_.front();
  const std::int64_t chunk = std::min(left, kStepChunk);
  for (std::int64_t i = 0; i < chunk; ++i) simulation_->step();
  left -= chunk;
  if (left == 0) {
    ReplyFn reply = std::move(done);
    pending_steps_.pop_front();
    publish();
    if (reply) {
      reply(CommandReply{std::nullopt,
                         {{"sim_time", simulation_->time()}, {"step", simulation_->step_count()}}});
    }
  }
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

void SimLoop::run() {
  std::deque<Command> batch;
  while (true) {
    {
      std::unique_lock lock(queue_mutex_);
      const bool idle = paused_ && pending_steps_.empty();
      if (queue_.empty() && !stopping_) {
        if (idle) {
          queue_cv_.wait(lock, [&] { return !queue_.empty() || stopping_; });
        } else if (rtf_ && pending_steps_.empty()) {
          const double dt = simulation_->timestep();
          const double next = (simulation_->time() + dt - sim_anchor_) / *rtf_;
          const auto due = wall_anchor_ + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double>(next));
          queue_cv_.wait_until(lock, due, [&] { return !queue_.empty() || stopping_; });
        }
      }
      if (stopping_) return;
      batch.swap(queue_);
    }
    if (!batch.empty()) {
      const double time_before = simulation_->time();
      std::vector<std::pair<ReplyFn, CommandReply>> replies;
      for (auto& command : batch) {
        if (auto reply = execute(command)) replies.push_back(std::move(*reply));
      }
      batch.clear();
      if (simulation_->time() != time_before) reanchor();  // a reset moved the clock
      // Publish first: a client that got its reply must see the state it produced.
      publish();
      for (auto& [done, reply] : replies) done(std::move(reply));
    }
    if (!pending_steps_.empty()) {
      run_pending_steps();
    } else if (!paused_) {
      run_paced();
    }
  }
}

}  // namespace porthos::sim
