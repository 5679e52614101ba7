#include "jobs/job.hpp"

#include <algorithm>
#include <type_traits>

namespace porthos::jobs {

std::string_view to_string(JobKind kind) {
  switch (kind) {
    case JobKind::plan:
      return "plan";
    case JobKind::execute:
      return "execute";
    case JobKind::task:
      return "task";
  }
  return "plan";
}

std::string_view to_string(JobState state) {
  switch (state) {
    case JobState::queued:
      return "queued";
    case JobState::running:
      return "running";
    case JobState::succeeded:
      return "succeeded";
    case JobState::failed:
      return "failed";
    case JobState::canceled:
      return "canceled";
  }
  return "failed";
}

bool finished(JobState state) {
  return state == JobState::succeeded || state == JobState::failed || state == JobState::canceled;
}

namespace {

// A request as its job shows it: large ones (explicit trajectories) by their size only.
nlohmann::json bounded_echo(nlohmann::json request) {
  const auto size = request.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).size();
  if (size <= Job::kMaxRequestEcho) return request;
  return {{"omitted", true}, {"bytes", size}};
}

}  // namespace

Job::Job(std::string id, JobKind kind, MotionGroup group, nlohmann::json request)
    : id_(std::move(id)),
      kind_(kind),
      group_(group),
      request_(std::make_shared<const nlohmann::json>(bounded_echo(std::move(request)))),
      created_(Clock::now()) {}

JobState Job::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

JobView Job::view() const {
  std::lock_guard lock(mutex_);
  return {id_,      kind_,  group_,   state_,    error_, created_,
          started_, ended_, request_, progress_, result_};
}

void Job::start() {
  std::vector<std::function<void(const Job&)>> listeners;
  {
    std::lock_guard lock(mutex_);
    if (state_ != JobState::queued) return;
    state_ = JobState::running;
    started_ = Clock::now();
    listeners = on_change_;
  }
  for (auto& listener : listeners) listener(*this);
}

void Job::finish(JobState state, const std::string& error, JobResult result) {
  std::vector<std::function<void(const Job&)>> callbacks;
  std::vector<std::function<void(const Job&)>> listeners;
  {
    std::lock_guard lock(mutex_);
    if (finished(state_)) return;
    state_ = state;
    error_ = error;
    if (!std::holds_alternative<std::monostate>(result)) result_ = std::move(result);
    if (state == JobState::succeeded) {
      // Done is all of it, whatever the last report before the end said.
      std::visit(
          [](auto& progress) {
            if constexpr (!std::is_same_v<std::decay_t<decltype(progress)>, std::monostate>) {
              progress.fraction = 1.0;
            }
          },
          progress_);
    }
    ended_ = Clock::now();
    if (!started_) started_ = ended_;
    callbacks.swap(on_finished_);
    listeners.swap(on_change_);
    on_cancel_ = nullptr;
  }
  for (auto& listener : listeners) listener(*this);
  for (auto& callback : callbacks) callback(*this);
}

void Job::succeed(JobResult result) { finish(JobState::succeeded, "", std::move(result)); }
void Job::fail(const std::string& error, JobResult result) {
  finish(JobState::failed, error, std::move(result));
}
void Job::cancelled(const std::string& why, JobResult result) {
  finish(JobState::canceled, why, std::move(result));
}

void Job::set_progress(JobProgress progress) {
  std::vector<std::function<void(const Job&)>> listeners;
  {
    std::lock_guard lock(mutex_);
    if (finished(state_)) return;
    progress_ = std::move(progress);
    listeners = on_change_;
  }
  for (auto& listener : listeners) listener(*this);
}

JobResult Job::result() const {
  std::lock_guard lock(mutex_);
  return result_;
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
  bool already = false;
  {
    std::lock_guard lock(mutex_);
    if (finished(state_)) return;
    on_cancel_ = std::move(on_cancel);
    already = cancel_.load();
  }
  // A cancel that came before the work could carry it: carry it now.
  if (already) request_cancel();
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

void Job::on_change(std::function<void(const Job&)> callback) {
  std::lock_guard lock(mutex_);
  if (!finished(state_)) on_change_.push_back(std::move(callback));
}

void Job::set_trace_columns(std::vector<std::string> columns) {
  std::lock_guard lock(mutex_);
  trace_.columns = std::move(columns);
}

void Job::add_trace(double t, std::vector<double> desired, std::vector<double> actual) {
  std::lock_guard lock(mutex_);
  if (trace_dropped_ || trace_offered_++ % trace_stride_ != 0) return;
  trace_.time.push_back(t);
  trace_.desired.push_back(std::move(desired));
  trace_.actual.push_back(std::move(actual));
  if (trace_.time.size() < kMaxTraceSamples) return;
  // Full: keep every other sample, and from now on take half as many.
  const auto halve = [](auto& v) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < v.size(); i += 2) v[kept++] = std::move(v[i]);
    v.resize(kept);
  };
  halve(trace_.time);
  halve(trace_.desired);
  halve(trace_.actual);
  trace_stride_ *= 2;
}

Trace Job::trace_page(std::size_t offset, std::size_t limit) const {
  std::lock_guard lock(mutex_);
  Trace page;
  page.columns = trace_.columns;
  page.total = trace_.time.size();
  page.offset = std::min(offset, page.total);
  page.dropped = trace_dropped_;
  const std::size_t end = page.offset + std::min(limit, page.total - page.offset);
  page.time.assign(trace_.time.begin() + page.offset, trace_.time.begin() + end);
  page.desired.assign(trace_.desired.begin() + page.offset, trace_.desired.begin() + end);
  page.actual.assign(trace_.actual.begin() + page.offset, trace_.actual.begin() + end);
  return page;
}

std::size_t Job::trace_bytes() const {
  std::lock_guard lock(mutex_);
  constexpr std::size_t kAllocationOverhead = 16;  // glibc malloc, per row
  const std::size_t row = trace_.columns.size() * sizeof(double) + kAllocationOverhead;
  return trace_.time.capacity() * sizeof(double) +
         (trace_.desired.capacity() + trace_.actual.capacity()) * sizeof(std::vector<double>) +
         (trace_.desired.size() + trace_.actual.size()) * row;
}

void Job::drop_trace() {
  std::lock_guard lock(mutex_);
  trace_dropped_ = true;
  // Swapped with empty vectors: assigning {} would keep the capacity (and the memory).
  std::vector<double>().swap(trace_.time);
  std::vector<std::vector<double>>().swap(trace_.desired);
  std::vector<std::vector<double>>().swap(trace_.actual);
}

}  // namespace porthos::jobs
