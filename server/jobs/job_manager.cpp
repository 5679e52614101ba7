#include "jobs/job_manager.hpp"

#include <algorithm>

#include <spdlog/spdlog.h>

namespace porthos::jobs {

JobManager::JobManager(std::size_t workers, std::size_t queue, std::size_t keep)
    : queue_capacity_(queue), keep_(keep) {
  std::lock_guard lock(mutex_);
  for (std::size_t i = 0; i < std::max<std::size_t>(workers, 1); ++i) start_worker();
  watchdog_ = std::thread([this] { watchdog(); });
}

void JobManager::start_worker() {
  auto worker = std::make_shared<Worker>();
  worker->thread = std::thread([this, worker] { this->worker(worker); });
  workers_.push_back(std::move(worker));
}

std::size_t JobManager::workers() const {
  std::lock_guard lock(mutex_);
  return workers_.size();
}

std::size_t JobManager::abandoned() const {
  std::lock_guard lock(mutex_);
  return abandoned_;
}

void JobManager::watchdog() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    watchdog_cv_.wait_for(lock, std::chrono::milliseconds(100));
    const auto now = std::chrono::steady_clock::now();
    std::erase_if(abandoned_workers_, [](const auto& w) { return w->exited; });
    std::vector<JobPtr> overdue;
    for (std::size_t i = 0; i < workers_.size(); ++i) {
      const auto worker = workers_[i];
      if (!worker->job || worker->abandoned || now < worker->deadline) continue;
      worker->abandoned = true;
      worker->thread.detach();  // it exits by itself once its planner returns
      overdue.push_back(worker->job);
      abandoned_workers_.push_back(worker);
      workers_.erase(workers_.begin() + static_cast<std::ptrdiff_t>(i--));
      ++abandoned_;
    }
    if (overdue.empty()) continue;
    lock.unlock();
    // Failed before their replacements start, so that no later job can finish first.
    for (const auto& job : overdue) {
      spdlog::error("job {} ran past its budget; its worker is abandoned and replaced", job->id());
      job->request_cancel();
      job->fail("the planner did not stop within its budget and was abandoned");
    }
    lock.lock();
    if (stopping_) break;
    for (std::size_t k = 0; k < overdue.size(); ++k) start_worker();
  }
}

JobManager::~JobManager() { stop(); }

void JobManager::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  for (auto& job : list()) {
    if (!finished(job->state())) job->request_cancel();
  }
  cv_.notify_all();
  watchdog_cv_.notify_all();
  if (watchdog_.joinable()) watchdog_.join();
  std::vector<std::shared_ptr<Worker>> workers;
  std::vector<std::shared_ptr<Worker>> abandoned;
  {
    std::lock_guard lock(mutex_);
    workers = workers_;
    abandoned = abandoned_workers_;
  }
  // Bounded: a planner that ignores its termination condition must not hang the shutdown. A
  // worker still running after the grace period is left to the process's exit.
  {
    std::unique_lock lock(mutex_);
    exited_cv_.wait_for(lock, kStopGrace, [&] {
      return std::all_of(workers.begin(), workers.end(), [](const auto& w) { return w->exited; });
    });
  }
  for (auto& worker : workers) let_go_or_join(*worker);
  for (auto& worker : abandoned) let_go_or_join(*worker);
  std::deque<Task> left;
  {
    std::lock_guard lock(mutex_);
    left.swap(queue_);
  }
  for (auto& task : left) task.job->cancelled("server is stopping");
}

JobPtr JobManager::register_job(JobKind kind, MotionGroup group, nlohmann::json request) {
  auto job =
      std::make_shared<Job>("job-" + std::to_string(next_id_++), kind, group, std::move(request));
  jobs_[job->id()] = job;
  order_.push_back(job->id());
  prune();
  return job;
}

JobPtr JobManager::add(JobKind kind, MotionGroup group, nlohmann::json request) {
  JobPtr job;
  std::vector<std::function<void(const JobPtr&)>> listeners;
  {
    std::lock_guard lock(mutex_);
    job = register_job(kind, group, std::move(request));
    listeners = on_new_job_;
  }
  for (auto& listener : listeners) listener(job);
  return job;
}

Result<JobPtr> JobManager::submit(JobKind kind, MotionGroup group, nlohmann::json request,
                                  std::function<void(Job&)> work,
                                  std::chrono::milliseconds budget) {
  JobPtr job;
  std::vector<std::function<void(const JobPtr&)>> listeners;
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return Error(ErrorCode::unavailable, "server is stopping");
    if (queue_.size() >= queue_capacity_) {
      return Error(
          ErrorCode::queue_full,
          "the planning queue is full (" + std::to_string(queue_capacity_) + " jobs); retry later");
    }
    job = register_job(kind, group, std::move(request));
    listeners = on_new_job_;
  }
  // Listeners (stream subscribers) hear of the job before a worker can start it, so they see
  // every change.
  for (auto& listener : listeners) listener(job);
  bool stopping = false;
  {
    std::lock_guard lock(mutex_);
    stopping = stopping_;
    if (!stopping) queue_.push_back({job, std::move(work), budget});
  }
  if (stopping) {
    job->fail("server is stopping");
    return Error(ErrorCode::unavailable, "server is stopping");
  }
  cv_.notify_one();
  return job;
}

void JobManager::on_new_job(std::function<void(const JobPtr&)> callback) {
  std::lock_guard lock(mutex_);
  on_new_job_.push_back(std::move(callback));
}

void JobManager::discard(const std::string& id) {
  std::lock_guard lock(mutex_);
  jobs_.erase(id);
  order_.erase(std::remove(order_.begin(), order_.end(), id), order_.end());
}

JobPtr JobManager::find(const std::string& id) const {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

std::vector<JobPtr> JobManager::list() const {
  std::lock_guard lock(mutex_);
  std::vector<JobPtr> out;
  for (const auto& id : order_) out.push_back(jobs_.at(id));
  return out;
}

std::size_t JobManager::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

void JobManager::bound_traces() {
  // The finished executions' traces, newest first, until the budget is spent; older ones go.
  std::size_t kept = 0;
  for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
    const auto& job = jobs_.at(*it);
    if (!finished(job->state())) continue;
    kept += job->trace_bytes();
    if (kept > kTraceBudget) job->drop_trace();
  }
}

void JobManager::prune() {
  bound_traces();
  // Keep at most keep_ finished jobs; the oldest go first. Unfinished jobs always stay.
  std::size_t finished_count = 0;
  for (const auto& id : order_) finished_count += finished(jobs_.at(id)->state());
  for (auto it = order_.begin(); it != order_.end() && finished_count > keep_;) {
    if (finished(jobs_.at(*it)->state())) {
      jobs_.erase(*it);
      it = order_.erase(it);
      --finished_count;
    } else {
      ++it;
    }
  }
}

void JobManager::let_go_or_join(Worker& worker) {
  JobPtr running;
  {
    std::lock_guard gate(worker.gate);
    std::lock_guard lock(mutex_);
    // Still in its job (idle threads only need mutex_ to see stopping_ and leave).
    if (!worker.exited && (worker.job || worker.abandoned)) {
      worker.detached = true;
      running = worker.job;
    }
  }
  if (!worker.detached) {
    if (worker.thread.joinable()) worker.thread.join();
    return;
  }
  if (!worker.thread.joinable()) return;  // abandoned: detached already, its job failed
  spdlog::error("a planning worker did not stop within {} s; left running", kStopGrace.count());
  worker.thread.detach();
  if (running) running->fail("the server stopped while its planner ran past its budget");
}

void JobManager::worker(const std::shared_ptr<Worker>& self) {
  run_tasks(self);
  std::lock_guard gate(self->gate);
  if (self->detached) return;  // the manager may be gone
  std::lock_guard lock(mutex_);
  self->exited = true;
  exited_cv_.notify_all();
}

void JobManager::run_tasks(const std::shared_ptr<Worker>& self) {
  while (true) {
    Task task;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      task = std::move(queue_.front());
      queue_.pop_front();
      self->job = task.job;
      self->deadline = std::chrono::steady_clock::now() + task.budget;
    }
    if (task.job->cancel_requested()) {
      task.job->cancelled("canceled before it started");
    } else {
      task.job->start();
      try {
        task.work(*task.job);
      } catch (const std::exception& error) {
        spdlog::error("job {} failed: {}", task.job->id(), error.what());
        task.job->fail(error.what());
      }
      if (!finished(task.job->state())) task.job->fail("the job ended without a result");
    }
    std::lock_guard gate(self->gate);
    if (self->detached) return;  // stop() let this thread run on: the manager may be gone
    std::lock_guard lock(mutex_);
    if (self->abandoned) return;  // replaced while it ran: leave the pool
    self->job = nullptr;
  }
}

}  // namespace porthos::jobs
