#pragma once
// Jobs by id, and a bounded pool of planning workers with a bounded queue. Executions are jobs
// too, but they run in the simulation thread, not here.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "jobs/job.hpp"

namespace porthos::jobs {

class JobManager {
 public:
  // workers: planning threads; queue: jobs waiting beyond those running; keep: finished jobs kept.
  JobManager(std::size_t workers, std::size_t queue, std::size_t keep = 256);
  ~JobManager();
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  JobPtr create(const std::string& kind, const std::string& group, nlohmann::json request);
  // Runs `work` on a worker; false when the queue is full (the job is then forgotten).
  bool run(const JobPtr& job, std::function<void(Job&)> work);
  // Forgets a job that never became visible (refused before it ran).
  void discard(const std::string& id);

  JobPtr find(const std::string& id) const;
  std::vector<JobPtr> list() const;  // oldest first

  std::size_t workers() const { return threads_.size(); }
  std::size_t queue_capacity() const { return queue_capacity_; }
  std::size_t queued() const;

  void stop();

 private:
  struct Task {
    JobPtr job;
    std::function<void(Job&)> work;
  };
  void worker();
  void prune();

  const std::size_t queue_capacity_;
  const std::size_t keep_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Task> queue_;
  std::map<std::string, JobPtr> jobs_;
  std::vector<std::string> order_;
  std::uint64_t next_id_ = 1;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace porthos::jobs
