#pragma once
// The render thread: it creates and owns the Renderer (so the OpenGL context is current on it) and
// runs queued jobs with it, one at a time. Jobs never touch the simulation's mjData: they render
// from a snapshot they carry.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "render/renderer.hpp"

namespace porthos::render {

class RenderService {
 public:
  using Job = std::function<void(Renderer&)>;
  using Failure = std::function<void(const std::string& message)>;

  explicit RenderService(model::ScenePtr scene, std::size_t max_queue = 64);
  ~RenderService();
  RenderService(const RenderService&) = delete;
  RenderService& operator=(const RenderService&) = delete;

  // Queues a job. Returns false (and calls nothing) when the queue is full. A job that throws, or
  // that cannot run because rendering is unavailable, gets `failed` called with the reason.
  bool submit(Job job, Failure failed);

  // Blocks until the renderer is up (or failed); true when rendering works.
  bool wait_ready();
  int max_width() const { return max_width_.load(); }
  int max_height() const { return max_height_.load(); }
  std::uint64_t jobs_done() const { return jobs_done_.load(); }
  std::uint64_t jobs_failed() const { return jobs_failed_.load(); }

  void stop();

 private:
  struct Entry {
    Job job;
    Failure failed;
  };
  void run(model::ScenePtr scene);

  std::size_t max_queue_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Entry> queue_;
  bool stopping_ = false;
  bool ready_known_ = false;
  bool ready_ = false;
  std::string init_error_;
  std::atomic<int> max_width_{0};
  std::atomic<int> max_height_{0};
  std::atomic<std::uint64_t> jobs_done_{0};
  std::atomic<std::uint64_t> jobs_failed_{0};
  std::thread thread_;
};

}  // namespace porthos::render
