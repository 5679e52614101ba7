#pragma once
// How an execution reports while the simulation thread runs it: start, progress, trace samples
// (desired and actual) and its outcome. One interface for the arm's and the base's executions;
// the listener's methods are called on the simulation thread and must be short.

#include <string>
#include <vector>

namespace porthos::execution {

enum class ExecutionStatus { succeeded, canceled, failed };

template <class Sample, class Progress, class Outcome>
class ExecutionListener {
 public:
  using SampleType = Sample;
  using ProgressType = Progress;
  using OutcomeType = Outcome;
  virtual ~ExecutionListener() = default;
  virtual void started(double sim_time) = 0;
  virtual void progress(const Progress& progress) = 0;
  virtual void sample(double t, const Sample& desired, const Sample& actual) = 0;
  virtual void finished(const Outcome& outcome) = 0;
};

}  // namespace porthos::execution
