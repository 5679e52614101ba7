#include "perception/octomap_service.hpp"

#include <future>

#include <spdlog/spdlog.h>

#include "porthos/common/thread_priority.hpp"

#include "perception/self_filter.hpp"

namespace porthos::perception {

namespace {

constexpr auto kRenderTimeout = std::chrono::seconds(10);

// A Kinect depth frame with the robot's geometry at the same state.
struct SensorFrame {
  render::Frame frame;
  std::vector<RobotShape> robot;
};

}  // namespace

OctomapService::OctomapService(sim::SimLoop& sim, render::RenderService& renderer,
                               KinectSettings& kinect, OctomapConfig config)
    : sim_(sim), renderer_(renderer), kinect_(kinect), config_(config) {
  rebuild_tree();
  publish();
}

OctomapService::~OctomapService() { stop(); }

void OctomapService::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

void OctomapService::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::deque<Request> left;
  {
    std::lock_guard lock(mutex_);
    left.swap(requests_);
  }
  for (auto& request : left) request.done("octomap service is stopping", nullptr);
}

OctomapSnapshotPtr OctomapService::latest() const {
  std::lock_guard lock(mutex_);
  return snapshot_;
}

OctomapConfig OctomapService::config() const {
  std::lock_guard lock(mutex_);
  return config_;
}

void OctomapService::post(Request request) {
  {
    std::lock_guard lock(mutex_);
    if (!stopping_) {
      requests_.push_back(std::move(request));
      cv_.notify_all();
      return;
    }
  }
  request.done("octomap service is stopping", nullptr);
}

void OctomapService::configure(const OctomapConfig& config, Done done) {
  post({Action::configure, config, std::move(done)});
}
void OctomapService::reset(Done done) { post({Action::reset, {}, std::move(done)}); }
void OctomapService::integrate_now(Done done) { post({Action::integrate, {}, std::move(done)}); }

void OctomapService::rebuild_tree() {
  const auto config = this->config();
  tree_ = std::make_unique<octomap::OcTree>(config.resolution);
  tree_->setProbHit(config.prob_hit);
  tree_->setProbMiss(config.prob_miss);
  tree_->setClampingThresMin(config.clamping_min);
  tree_->setClampingThresMax(config.clamping_max);
  frames_ = 0;
  total_ms_ = 0.0;
  last_sim_time_ = -1.0;
  last_step_ = UINT64_MAX;
  last_ = {};
  ++version_;
}

void OctomapService::publish() {
  auto snapshot = std::make_shared<OctomapSnapshot>();
  snapshot->tree = std::make_shared<const octomap::OcTree>(*tree_);  // deep copy
  snapshot->version = version_;
  snapshot->frames = frames_;
  snapshot->last_frame_sim_time = last_sim_time_;
  snapshot->last = last_;
  snapshot->mean_integration_ms = frames_ > 0 ? total_ms_ / frames_ : 0.0;
  snapshot->leaf_count = tree_->getNumLeafNodes();
  for (auto it = tree_->begin_leafs(); it != tree_->end_leafs(); ++it) {
    if (tree_->isNodeOccupied(*it)) ++snapshot->occupied_count;
  }
  snapshot->memory_bytes = tree_->memoryUsage();
  snapshot->config = config();
  std::lock_guard lock(mutex_);
  snapshot_ = std::move(snapshot);
}

std::optional<std::string> OctomapService::integrate_once() {
  const auto state = sim_.latest();
  const auto config = this->config();
  const auto kinect = kinect_.get();
  const std::uint64_t index = kinect_.next_frame();

  auto result = std::make_shared<std::promise<SensorFrame>>();
  auto future = result->get_future();
  const bool queued = renderer_.submit(
      [state, kinect, index, result](render::Renderer& renderer) {
        render::RenderRequest request;
        request.view.camera_id = state->scene->robot.kinect_camera();
        request.rgb = false;
        SensorFrame out;
        out.frame = renderer.render(*state, request);
        kinect.apply(out.frame.depth, index);
        out.robot = robot_shapes(*state->scene->model, renderer.pose(*state), state->scene->robot);
        result->set_value(std::move(out));
      },
      [result](const std::string& message) {
        result->set_exception(std::make_exception_ptr(std::runtime_error(message)));
      });
  if (!queued) return "render queue full";
  if (future.wait_for(kRenderTimeout) != std::future_status::ready) return "render timed out";
  SensorFrame sensor;
  try {
    sensor = future.get();
  } catch (const std::exception& error) {
    return std::string("render failed: ") + error.what();
  }

  if (tree_->memoryUsage() > kMaxTreeBytes) {
    return "the OctoMap holds " + std::to_string(tree_->memoryUsage() >> 20) +
           " MiB, over its limit of " + std::to_string(kMaxTreeBytes >> 20) +
           " MiB: reset it or choose a coarser resolution";
  }
  const auto mask = self_mask(sensor.frame, sensor.robot, config.self_filter_padding);
  try {
    last_ = integrator_.integrate(*tree_, sensor.frame, mask, {config.max_range});
  } catch (const std::exception& error) {  // e.g. bad_alloc: report it, keep the service
    return std::string("integration failed: ") + error.what();
  }
  ++frames_;
  ++version_;
  total_ms_ += last_.milliseconds;
  last_sim_time_ = state->sim_time;
  last_step_ = state->step;
  publish();
  return std::nullopt;
}

void OctomapService::run() {
  prioritize_this_thread(ThreadRole::perception);
  using Clock = std::chrono::steady_clock;
  auto next = Clock::now();
  while (true) {
    std::optional<Request> request;
    {
      std::unique_lock lock(mutex_);
      const auto ready = [&] { return stopping_ || !requests_.empty(); };
      if (config_.enabled && config_.rate_hz > 0.0) {
        cv_.wait_until(lock, next, ready);
      } else {
        cv_.wait(lock, ready);
      }
      if (stopping_) return;
      if (!requests_.empty()) {
        request = std::move(requests_.front());
        requests_.pop_front();
      }
    }
    if (request) {
      std::optional<std::string> error;
      switch (request->action) {
        case Action::configure: {
          const bool new_tree = request->config.resolution != config().resolution;
          {
            std::lock_guard lock(mutex_);
            config_ = request->config;
          }
          if (new_tree) {
            rebuild_tree();
          } else {
            tree_->setProbHit(config_.prob_hit);
            tree_->setProbMiss(config_.prob_miss);
            tree_->setClampingThresMin(config_.clamping_min);
            tree_->setClampingThresMax(config_.clamping_max);
          }
          publish();
          break;
        }
        case Action::reset:
          rebuild_tree();
          publish();
          break;
        case Action::integrate:
          error = integrate_once();
          break;
      }
      request->done(error, latest());
      continue;
    }
    // Periodic frame: skip it when the simulation has not moved since the last one (paused).
    const auto period = std::chrono::duration<double>(1.0 / std::max(config().rate_hz, 1e-3));
    next = Clock::now() + std::chrono::duration_cast<Clock::duration>(period);
    if (sim_.latest()->step == last_step_) continue;
    if (auto error = integrate_once()) {
      // Said once a minute at most: a full map would otherwise log every frame.
      const auto now = Clock::now();
      if (now - last_warning_ > std::chrono::minutes(1)) {
        spdlog::warn("octomap frame skipped: {}", *error);
        last_warning_ = now;
      }
    }
  }
}

}  // namespace porthos::perception
