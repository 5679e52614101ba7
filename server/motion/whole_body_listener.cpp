#include "motion/whole_body_listener.hpp"

namespace porthos::motion {

using execution::ExecutionStatus;

class WholeBodyListener::ArmHalf : public execution::ArmExecutionListener {
 public:
  explicit ArmHalf(std::shared_ptr<WholeBodyListener> whole) : whole_(std::move(whole)) {}
  void started(double) override { whole_->started(); }
  void progress(const execution::ArmProgress&) override {}  // the base's progress stands for both
  void sample(double t, const std::vector<double>& desired,
              const std::vector<double>& actual) override {
    whole_->job_->add_trace(t, desired, actual);
  }
  void finished(const execution::ArmExecutionOutcome& outcome) override {
    whole_->arm_ = outcome;
    whole_->finished_half(outcome.status, outcome.error);
  }

 private:
  std::shared_ptr<WholeBodyListener> whole_;
};

class WholeBodyListener::BaseHalf : public execution::BaseExecutionListener {
 public:
  explicit BaseHalf(std::shared_ptr<WholeBodyListener> whole) : whole_(std::move(whole)) {}
  void started(double) override { whole_->started(); }
  void progress(const execution::BaseProgress& progress) override {
    whole_->job_->set_progress(progress);
  }
  void sample(double, const planning::Pose2D&, const planning::Pose2D&) override {}
  void finished(const execution::BaseExecutionOutcome& outcome) override {
    whole_->base_ = outcome;
    whole_->finished_half(outcome.status, outcome.error);
  }

 private:
  std::shared_ptr<WholeBodyListener> whole_;
};

std::shared_ptr<execution::ArmExecutionListener> WholeBodyListener::arm() {
  return std::make_shared<ArmHalf>(shared_from_this());
}

std::shared_ptr<execution::BaseExecutionListener> WholeBodyListener::base() {
  return std::make_shared<BaseHalf>(shared_from_this());
}

void WholeBodyListener::started() {
  if (started_) return;
  started_ = true;
  job_->start();
}

void WholeBodyListener::finished_half(ExecutionStatus status, const std::string& error) {
  if (status != ExecutionStatus::succeeded && outcome_.status == ExecutionStatus::succeeded) {
    outcome_.status = status;
    outcome_.error = error;
  }
  if (status != ExecutionStatus::succeeded && !stop_asked_ && !(arm_ && base_)) {
    stop_asked_ = true;
    stop_other_();
  }
  finish_if_both();
}

void WholeBodyListener::finish_if_both() {
  if (!arm_ || !base_) return;
  outcome_.arm = *arm_;
  outcome_.base = *base_;
  switch (outcome_.status) {
    case ExecutionStatus::succeeded:
      job_->succeed(outcome_);
      break;
    case ExecutionStatus::canceled:
      job_->cancelled("canceled", outcome_);
      break;
    case ExecutionStatus::failed:
      job_->fail(outcome_.error, outcome_);
      break;
  }
}

}  // namespace porthos::motion
