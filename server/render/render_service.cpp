#include "render/render_service.hpp"

#include <memory>

#include <spdlog/spdlog.h>

#include "porthos/common/thread_priority.hpp"

namespace porthos::render {

RenderService::RenderService(model::ScenePtr scene, std::size_t max_queue) : max_queue_(max_queue) {
  thread_ = std::thread([this, scene = std::move(scene)]() mutable { run(std::move(scene)); });
}

RenderService::~RenderService() { stop(); }

void RenderService::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::deque<Entry> left;
  {
    std::lock_guard lock(mutex_);
    left.swap(queue_);
  }
  for (auto& entry : left) entry.failed("renderer is stopping");
}

bool RenderService::submit(Job job, Failure failed) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) {
      failed("renderer is stopping");
      return true;
    }
    if (queue_.size() >= max_queue_) return false;
    queue_.push_back({std::move(job), std::move(failed)});
  }
  cv_.notify_one();
  return true;
}

bool RenderService::wait_ready() {
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [&] { return ready_known_; });
  return ready_;
}

void RenderService::run(model::ScenePtr scene) {
  prioritize_this_thread(ThreadRole::perception);  // the live OctoMap's frames are rendered here
  std::unique_ptr<Renderer> renderer;
  try {
    renderer = std::make_unique<Renderer>(std::move(scene));
    max_width_ = renderer->max_width();
    max_height_ = renderer->max_height();
  } catch (const std::exception& error) {
    spdlog::error("rendering unavailable: {}", error.what());
    std::lock_guard lock(mutex_);
    init_error_ = error.what();
  }
  {
    std::lock_guard lock(mutex_);
    ready_known_ = true;
    ready_ = renderer != nullptr;
  }
  cv_.notify_all();

  while (true) {
    Entry entry;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      entry = std::move(queue_.front());
      queue_.pop_front();
    }
    if (!renderer) {
      entry.failed("rendering unavailable: " + init_error_);
      ++jobs_failed_;
      continue;
    }
    try {
      entry.job(*renderer);
      ++jobs_done_;
    } catch (const std::exception& error) {
      // The renderer rebuilds its context on the next job if this one lost it.
      spdlog::warn("render job failed: {}", error.what());
      ++jobs_failed_;
      entry.failed(error.what());
    }
  }
}

}  // namespace porthos::render
