#pragma once
// Reports an execution (arm or base) into its job: progress, trace and outcome. One class for both
// kinds of execution; it is called on the simulation thread.

#include <vector>

#include "execution/arm_execution.hpp"
#include "execution/base_execution.hpp"
#include "jobs/job.hpp"

namespace porthos::motion {

inline std::vector<double> trace_values(const std::vector<double>& values) { return values; }
inline std::vector<double> trace_values(const planning::Pose2D& pose) {
  return {pose.x, pose.y, pose.theta};
}

template <class Listener>
class JobListener : public Listener {
 public:
  using Sample = typename Listener::SampleType;
  using Progress = typename Listener::ProgressType;
  using Outcome = typename Listener::OutcomeType;

  explicit JobListener(jobs::JobPtr job) : job_(std::move(job)) {}

  void started(double) override { job_->start(); }
  void progress(const Progress& progress) override { job_->set_progress(progress); }
  void sample(double t, const Sample& desired, const Sample& actual) override {
    job_->add_trace(t, trace_values(desired), trace_values(actual));
  }
  void finished(const Outcome& outcome) override {
    switch (outcome.status) {
      case execution::ExecutionStatus::succeeded:
        job_->succeed(outcome);
        break;
      case execution::ExecutionStatus::canceled:
        job_->cancelled("canceled", outcome);
        break;
      case execution::ExecutionStatus::failed:
        job_->fail(outcome.error, outcome);
        break;
    }
  }

 private:
  jobs::JobPtr job_;
};

using ArmJobListener = JobListener<execution::ArmExecutionListener>;
using BaseJobListener = JobListener<execution::BaseExecutionListener>;

}  // namespace porthos::motion
