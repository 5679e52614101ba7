#pragma once
// Jobs by id, and a bounded pool of planning workers with a bounded queue. Executions and tasks are
// jobs too, but their work runs elsewhere (the simulation thread, stage by stage).
//
// A planner that ignores its termination condition (OMPL 1.5's BiTRRT can) must not take a
// worker for good: a watchdog fails a job that runs past its budget, abandons its thread (it exits
// when the planner finally returns) and starts another worker in its place.

#include <chrono>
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
#include "porthos/common/result.hpp"

namespace porthos::jobs {

class JobManager {
 public:
  // workers: planning threads; queue: jobs waiting beyond those running; keep: finished jobs kept.
  // How long stop() waits for the workers before leaving a stuck one to the process exit.
  static constexpr std::chrono::seconds kStopGrace{2};
  // Bytes the finished jobs' traces may hold in all (the newest kept first); checked whenever
  // a job is registered.
  static constexpr std::size_t kTraceBudget = std::size_t{64} << 20;

  JobManager(std::size_t workers, std::size_t queue, std::size_t keep = 256);
  ~JobManager();
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  // A job whose `work` runs on a planning worker, for at most `budget` of wall time from its
  // start. Error queue_full when the queue is full, and unavailable once stopping; either way
  // nothing is registered.
  Result<JobPtr> submit(JobKind kind, MotionGroup group, nlohmann::json request,
                        std::function<void(Job&)> work,
                        std::chrono::milliseconds budget = std::chrono::minutes(10));
  // A job whose work runs elsewhere (an execution, a task).
  JobPtr add(JobKind kind, MotionGroup group, nlohmann::json request);
  // Forgets a job that never became visible (refused before it ran).
  void discard(const std::string& id);

  JobPtr find(const std::string& id) const;
  std::vector<JobPtr> list() const;  // oldest first

  // Called for every job registered from now on (stream subscribers).
  void on_new_job(std::function<void(const JobPtr&)> callback);

  std::size_t workers() const;
  // Workers given up on since the start (their planners ran past the budget).
  std::size_t abandoned() const;
  std::size_t queue_capacity() const { return queue_capacity_; }
  std::size_t queued() const;

  // Cancels every unfinished job, waits for the workers, answers the queue as canceled.
  void stop();

 private:
  struct Task {
    JobPtr job;
    std::function<void(Job&)> work;
    std::chrono::milliseconds budget;
  };
  // A planning thread and what it runs now (all under mutex_ but the thread object, `gate` and
  // `detached`). The thread holds the Worker (a shared_ptr), so the Worker outlives the manager.
  struct Worker {
    std::thread thread;
    JobPtr job;
    std::chrono::steady_clock::time_point deadline;
    bool abandoned = false;
    bool exited = false;  // its loop has returned (mutex_)
    // Taken before mutex_ by the thread whenever its job returns, and by stop() when it lets a
    // thread run on: once `detached` is set the manager may be destroyed, so the thread must
    // not touch it again.
    std::mutex gate;
    bool detached = false;  // gate
  };
  JobPtr register_job(JobKind kind, MotionGroup group, nlohmann::json request);  // mutex_ held
  void start_worker();                                                           // mutex_ held
  void worker(const std::shared_ptr<Worker>& self);
  // stop(): joins a worker that has left its job, lets one still in it run on (detached).
  void let_go_or_join(Worker& worker);
  void run_tasks(const std::shared_ptr<Worker>& self);  // the worker's loop
  void watchdog();
  void prune();
  void bound_traces();  // mutex_ held

  const std::size_t queue_capacity_;
  const std::size_t keep_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;           // workers wait on it
  std::condition_variable watchdog_cv_;  // the watchdog sleeps on it
  std::condition_variable exited_cv_;    // a worker's loop returned
  std::deque<Task> queue_;
  std::map<std::string, JobPtr> jobs_;
  std::vector<std::string> order_;
  std::uint64_t next_id_ = 1;
  bool stopping_ = false;
  std::vector<std::function<void(const JobPtr&)>> on_new_job_;
  std::vector<std::shared_ptr<Worker>> workers_;
  std::vector<std::shared_ptr<Worker>> abandoned_workers_;  // replaced, perhaps still running
  std::size_t abandoned_ = 0;
  std::thread watchdog_;
};

}  // namespace porthos::jobs
