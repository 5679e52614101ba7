#pragma once
// A job: a plan or an execution, with its lifecycle (queued, running, succeeded, failed,
// canceled), request, result and progress. Shared between the thread doing the work and the HTTP
// threads reading it; every field behind `mutex`, except the cancel flag.

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace porthos::planning {
struct ArmPlanResult;
struct BasePlanResult;
}

namespace porthos::jobs {

enum class JobState { queued, running, succeeded, failed, canceled };
const char* to_string(JobState state);
bool finished(JobState state);

// Desired and actual joint positions over an execution (thesis figures 4.1-4.8).
struct Trace {
  std::vector<std::string> joints;
  std::vector<double> time;                  // s since the execution started
  std::vector<std::vector<double>> desired;
  std::vector<std::vector<double>> actual;
};

class Job {
 public:
  Job(std::string id, std::string kind, std::string group, nlohmann::json request);

  const std::string& id() const { return id_; }
  const std::string& kind() const { return kind_; }    // "plan" | "execute"
  const std::string& group() const { return group_; }  // "arm" | "base"

  JobState state() const;
  void start();
  void succeed(nlohmann::json result);
  void fail(const std::string& error, nlohmann::json result = nullptr);
  void cancelled(const std::string& why, nlohmann::json result = nullptr);
  void set_progress(nlohmann::json progress);

  // Asks the work to stop; `on_cancel` (set by the work) carries it where it must go.
  void request_cancel();
  bool cancel_requested() const { return cancel_.load(); }
  void set_on_cancel(std::function<void()> on_cancel);

  // Called once when the job reaches a final state (on the thread that finishes it).
  void on_finished(std::function<void(const Job&)> callback);

  nlohmann::json to_json() const;
  nlohmann::json result() const;

  // Typed outputs for later jobs (an execution of this plan).
  void set_arm_plan(std::shared_ptr<const planning::ArmPlanResult> plan);
  std::shared_ptr<const planning::ArmPlanResult> arm_plan() const;
  void set_base_plan(std::shared_ptr<const planning::BasePlanResult> plan);
  std::shared_ptr<const planning::BasePlanResult> base_plan() const;

  void set_trace_joints(std::vector<std::string> joints);
  void add_trace(double t, std::vector<double> desired, std::vector<double> actual);
  nlohmann::json trace_json() const;

 private:
  void finish(JobState state, const std::string& error, nlohmann::json result);

  const std::string id_;
  const std::string kind_;
  const std::string group_;
  const nlohmann::json request_;
  const std::chrono::system_clock::time_point created_;

  mutable std::mutex mutex_;
  JobState state_ = JobState::queued;
  std::string error_;
  nlohmann::json result_;
  nlohmann::json progress_;
  std::chrono::system_clock::time_point started_;
  std::chrono::system_clock::time_point ended_;
  std::function<void()> on_cancel_;
  std::vector<std::function<void(const Job&)>> on_finished_;
  std::shared_ptr<const planning::ArmPlanResult> arm_plan_;
  std::shared_ptr<const planning::BasePlanResult> base_plan_;
  Trace trace_;
  std::atomic<bool> cancel_{false};
};

using JobPtr = std::shared_ptr<Job>;

}  // namespace porthos::jobs
