#pragma once
// Reports a whole-body execution into its one job: the arm's and the base's executions, started
// in the same simulation step, each tell their half. The job starts with them, shows the base's
// progress, traces the arm, and ends when both halves have ended; when one half fails or is
// cancelled, `stop_other` is asked to stop the other. Called on the simulation thread only.

#include <functional>
#include <memory>
#include <optional>

#include "execution/arm_execution.hpp"
#include "execution/base_execution.hpp"
#include "jobs/job.hpp"

namespace porthos::motion {

class WholeBodyListener : public std::enable_shared_from_this<WholeBodyListener> {
 public:
  WholeBodyListener(jobs::JobPtr job, std::function<void()> stop_other)
      : job_(std::move(job)), stop_other_(std::move(stop_other)) {}

  std::shared_ptr<execution::ArmExecutionListener> arm();
  std::shared_ptr<execution::BaseExecutionListener> base();

 private:
  class ArmHalf;
  class BaseHalf;
  void started();
  void finished_half(execution::ExecutionStatus status, const std::string& error);
  void finish_if_both();

  jobs::JobPtr job_;
  std::function<void()> stop_other_;
  bool started_ = false;
  bool stop_asked_ = false;
  jobs::WholeBodyExecutionOutcome outcome_;
  std::optional<execution::ArmExecutionOutcome> arm_;
  std::optional<execution::BaseExecutionOutcome> base_;
};

}  // namespace porthos::motion
