#include "jobs/job.hpp"

namespace porthos::jobs {

namespace {

double unix_seconds(std::chrono::system_clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

}  // namespace

const char* to_string(JobState state) {
  switch (state) {
    case JobState::queued: return "queued";
    case JobState::running: return "running";
    case JobState::succeeded: return "succeeded";
    case JobState::failed: return "failed";
    case JobState::canceled: return "canceled";
  }
  return "failed";
}

bool finished(JobState state) {
  return state == JobState::succeeded || state == JobState::failed || state == JobState::canceled;
}

Job::Job(std::string id, std::string kind, std::string group, nlohmann::json request)
    : id_(std::move(id)), kind_(std::move(kind)), group_(std::move(group)),
      request_(std::move(request)), created_(std::chrono::system_clock::now()) {}

JobState Job::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

void Job::start() {
  std::lock_guard lock(mutex_);
  if (state_ != JobState::queued) return;
  state_ = JobState::running;
  started_ = std::chrono::system_clock::now();
}

void Job::finish(JobState state, const std::string& error, nlohmann::json result) {
  std::vector<std::function<void(const Job&)>> callbacks;
  {
    std::lock_guard lock(mutex_);
    if (finished(state_)) return;
    state_ = state;
    error_ = error;
    if (!result.is_null()) result_ = std::move(result);
    ended_ = std::chrono::system_clock::now();
    if (started_ == std::chrono::system_clock::time_point{}) started_ = ended_;
    callbacks.swap(on_finished_);
    on_cancel_ = nullptr;
  }
  for (auto& callback : callbacks) callback(*this);
}

void Job::succeed(nlohmann::json result) { finish(JobState::succeeded, "", std::move(result)); }
void Job::fail(const std::string& error, nlohmann::json result) {
  finish(JobState::failed, error, std::move(result));
}
void Job::cancelled(const std::string& why, nlohmann::json result) {
  finish(JobState::canceled, why, std::move(result));
}

void Job::set_progress(nlohmann::json progress) {
  std::lock_guard lock(mutex_);
  progress_ = std::move(progress);
}

void Job::request_cancel() {
  cancel_ = true;
  std::function<void()> carry;
  {
    std::lock_guard lock(mutex_);
    carry = on_cancel_;
  }
  if (carry) carry();
}

void Job::set_on_cancel(std::function<void()> on_cancel) {
  std::lock_guard lock(mutex_);
  on_cancel_ = std::move(on_cancel);
}

void Job::on_finished(std::function<void(const Job&)> callback) {
  {
    std::lock_guard lock(mutex_);
    if (!finished(state_)) {
      on_finished_.push_back(std::move(callback));
      return;
    }
  }
  callback(*this);
}

nlohmann::json Job::to_json() const {
  std::lock_guard lock(mutex_);
  nlohmann::json out = {{"id", id_},
                        {"kind", kind_},
                        {"group", group_},
                        {"status", to_string(state_)},
                        {"created_at", unix_seconds(created_)},
                        {"request", request_}};
  if (started_ != std::chrono::system_clock::time_point{}) {
    out["started_at"] = unix_seconds(started_);
  }
  if (finished(state_)) out["finished_at"] = unix_seconds(ended_);
  if (!error_.empty()) out["error"] = error_;
  if (!progress_.is_null()) out["progress"] = progress_;
  if (!result_.is_null()) out["result"] = result_;
  return out;
}

nlohmann::json Job::result() const {
  std::lock_guard lock(mutex_);
  return result_;
}

void Job::set_arm_plan(std::shared_ptr<const planning::ArmPlanResult> plan) {
  std::lock_guard lock(mutex_);
  arm_plan_ = std::move(plan);
}

std::shared_ptr<const planning::ArmPlanResult> Job::arm_plan() const {
  std::lock_guard lock(mutex_);
  return arm_plan_;
}

void Job::set_base_plan(std::shared_ptr<const planning::BasePlanResult> plan) {
  std::lock_guard lock(mutex_);
  base_plan_ = std::move(plan);
}

std::shared_ptr<const planning::BasePlanResult> Job::base_plan() const {
  std::lock_guard lock(mutex_);
  return base_plan_;
}

void Job::set_trace_joints(std::vector<std::string> joints) {
  std::lock_guard lock(mutex_);
  trace_.joints = std::move(joints);
}

void Job::add_trace(double t, std::vector<double> desired, std::vector<double> actual) {
  std::lock_guard lock(mutex_);
  trace_.time.push_back(t);
  trace_.desired.push_back(std::move(desired));
  trace_.actual.push_back(std::move(actual));
}

nlohmann::json Job::trace_json() const {
  std::lock_guard lock(mutex_);
  return {{"id", id_},
          {"joints", trace_.joints},
          {"time", trace_.time},
          {"desired", trace_.desired},
          {"actual", trace_.actual}};
}

}  // namespace porthos::jobs
