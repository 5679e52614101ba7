#pragma once
// A job: a plan, an execution or a task, with its lifecycle (queued, running, succeeded, failed,
// canceled), the request that made it, typed progress and result, and the trace of an execution.
// Shared between the thread doing the work and the threads reading it: every field is behind the
// job's mutex, except the cancel flag. Readers take a consistent copy (JobView); routes/ renders
// it as JSON.

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "execution/arm_execution.hpp"
#include "execution/base_execution.hpp"
#include "porthos/common/names.hpp"
#include "porthos/planning/arm_planner.hpp"
#include "porthos/planning/base_planner.hpp"
#include "porthos/planning/whole_body_planner.hpp"

namespace porthos::jobs {

enum class JobKind { plan, execute, task };
std::string_view to_string(JobKind kind);

enum class JobState { queued, running, succeeded, failed, canceled };
std::string_view to_string(JobState state);
bool finished(JobState state);

// Progress of a task (a chain of plans and executions): the stage it is in.
struct TaskProgress {
  std::string stage;
  std::size_t stage_index = 0;  // 0-based
  std::size_t stages = 0;
  double fraction = 0.0;  // of the current stage, when it knows
};

// One stage of a finished (or stopped) task.
struct TaskStage {
  std::string name;
  JobState state = JobState::succeeded;
  std::string error;
  double planning_time = 0.0;   // s of wall time spent planning this stage
  double execution_time = 0.0;  // s of simulated time spent moving
  double sim_time_start = 0.0;
  double sim_time_end = 0.0;
  std::map<std::string, double> figures;  // stage-specific numbers (errors, distances)
};

struct TaskReport {
  std::vector<TaskStage> stages;
  std::map<std::string, double> figures;  // task-wide numbers (final placement error, ...)
  std::optional<std::string> holding;     // what the gripper holds at the end
};

using JobProgress =
    std::variant<std::monostate, execution::ArmProgress, execution::BaseProgress, TaskProgress>;
// A whole-body execution: its arm and base halves, started in the same simulation step; the
// status is the first failure or cancel of either, else succeeded.
struct WholeBodyExecutionOutcome {
  execution::ExecutionStatus status = execution::ExecutionStatus::succeeded;
  std::string error;
  execution::ArmExecutionOutcome arm;
  execution::BaseExecutionOutcome base;
};

using JobResult =
    std::variant<std::monostate, std::shared_ptr<const planning::ArmPlanResult>,
                 std::shared_ptr<const planning::BasePlanResult>, execution::ArmExecutionOutcome,
                 execution::BaseExecutionOutcome, std::shared_ptr<const TaskReport>,
                 std::shared_ptr<const planning::WholeBodyPlanResult>, WholeBodyExecutionOutcome>;

// Desired and actual positions over an execution (thesis figures 4.1-4.8): joint positions for
// the arm, (x, y, theta) for the base.
struct Trace {
  std::vector<std::string> columns;
  std::vector<double> time;  // s since the execution started
  std::vector<std::vector<double>> desired;
  std::vector<std::vector<double>> actual;
  // A page of a trace holds the samples from `offset`, of `total` in the whole trace.
  std::size_t offset = 0;
  std::size_t total = 0;
  bool dropped = false;  // the job's trace was let go to bound the server's memory
};

using Clock = std::chrono::system_clock;

// A consistent copy of a job at one moment.
struct JobView {
  std::string id;
  JobKind kind = JobKind::plan;
  MotionGroup group = MotionGroup::arm;
  JobState state = JobState::queued;
  std::string error;
  Clock::time_point created;
  std::optional<Clock::time_point> started;
  std::optional<Clock::time_point> ended;
  std::shared_ptr<const nlohmann::json> request;
  JobProgress progress;
  JobResult result;
};

class Job {
 public:
  // A request echo over this many bytes shows only its size.
  static constexpr std::size_t kMaxRequestEcho = 64 * 1024;
  // A trace keeps at most this many samples (10 min at 50 Hz); a longer execution's trace is
  // thinned to half its rate each time it fills.
  static constexpr std::size_t kMaxTraceSamples = 30000;

  Job(std::string id, JobKind kind, MotionGroup group, nlohmann::json request);

  const std::string& id() const { return id_; }
  JobKind kind() const { return kind_; }
  MotionGroup group() const { return group_; }

  JobState state() const;
  JobView view() const;
  void start();
  void succeed(JobResult result);
  void fail(const std::string& error, JobResult result = {});
  void cancelled(const std::string& why, JobResult result = {});
  void set_progress(JobProgress progress);
  JobResult result() const;

  // Asks the work to stop; `on_cancel` (set by the work) carries it where it must go.
  void request_cancel();
  bool cancel_requested() const { return cancel_.load(); }
  void set_on_cancel(std::function<void()> on_cancel);

  // Called once when the job reaches a final state (on the thread that finishes it), or at once
  // when it has already.
  void on_finished(std::function<void(const Job&)> callback);
  // Called on every progress change and once when it finishes (stream subscribers).
  void on_change(std::function<void(const Job&)> callback);

  void set_trace_columns(std::vector<std::string> columns);
  void add_trace(double t, std::vector<double> desired, std::vector<double> actual);
  // At most `limit` samples from `offset` (copying only those).
  Trace trace_page(std::size_t offset, std::size_t limit) const;
  std::size_t trace_bytes() const;  // about what the trace holds in memory
  void drop_trace();

 private:
  void finish(JobState state, const std::string& error, JobResult result);

  const std::string id_;
  const JobKind kind_;
  const MotionGroup group_;
  const std::shared_ptr<const nlohmann::json> request_;
  const Clock::time_point created_;

  mutable std::mutex mutex_;
  JobState state_ = JobState::queued;
  std::string error_;
  JobResult result_;
  JobProgress progress_;
  std::optional<Clock::time_point> started_;
  std::optional<Clock::time_point> ended_;
  std::function<void()> on_cancel_;
  std::vector<std::function<void(const Job&)>> on_finished_;
  std::vector<std::function<void(const Job&)>> on_change_;
  Trace trace_;
  std::size_t trace_stride_ = 1;  // keep one sample in this many
  std::size_t trace_offered_ = 0;
  bool trace_dropped_ = false;
  std::atomic<bool> cancel_{false};
};

using JobPtr = std::shared_ptr<Job>;

}  // namespace porthos::jobs
