// The job manager: a bounded queue of planning work, cancel, discard, pruning, listeners, stop.

#include <gtest/gtest.h>

#include <future>
#include <memory>

#include "jobs/job_manager.hpp"

using namespace porthos;
using jobs::JobKind;
using jobs::JobManager;
using jobs::JobState;

namespace {

// Work that holds its worker until released.
struct Gate {
  std::promise<void> opened;
  std::shared_future<void> open = opened.get_future().share();
  std::promise<void> entered;

  std::function<void(jobs::Job&)> work() {
    auto shared_open = open;
    return [this, shared_open](jobs::Job& job) {
      entered.set_value();
      shared_open.wait();
      job.succeed({});
    };
  }
};

std::function<void(jobs::Job&)> succeed() {
  return [](jobs::Job& job) { job.succeed({}); };
}

}  // namespace

TEST(JobManager, FinishedTracesShareABudgetAndTheOldestGoFirst) {
  JobManager manager(1, 2);
  std::vector<jobs::JobPtr> executions;
  for (int k = 0; k < 20; ++k) {  // 20 full arm traces of about 5 MB each: 100 MB
    auto job = manager.add(JobKind::execute, MotionGroup::arm, {});
    job->set_trace_columns(std::vector<std::string>(7, "joint"));
    for (std::size_t i = 0; i < jobs::Job::kMaxTraceSamples - 1; ++i) {
      job->add_trace(0.02 * static_cast<double>(i), std::vector<double>(7, 0.1),
                     std::vector<double>(7, 0.2));
    }
    job->succeed({});
    executions.push_back(job);
  }
  const auto running = manager.add(JobKind::execute, MotionGroup::arm, {});  // prunes
  std::size_t kept = 0;
  for (const auto& job : executions) kept += job->trace_bytes();
  EXPECT_LE(kept, JobManager::kTraceBudget);
  EXPECT_GT(kept, JobManager::kTraceBudget / 2);
  EXPECT_TRUE(executions.front()->trace_page(0, 10).dropped);
  EXPECT_EQ(executions.front()->trace_page(0, 10).total, 0u);
  const auto newest = executions.back()->trace_page(100, 10);
  EXPECT_FALSE(newest.dropped);
  EXPECT_EQ(newest.total, jobs::Job::kMaxTraceSamples - 1);
  EXPECT_EQ(newest.offset, 100u);
  ASSERT_EQ(newest.time.size(), 10u);
  EXPECT_DOUBLE_EQ(newest.time[0], 2.0);
  EXPECT_EQ(manager.find(executions.front()->id()), executions.front());  // the job stays
  EXPECT_TRUE(running->trace_page(0, 1).time.empty());
  manager.stop();
}

TEST(JobManager, TheQueueIsBoundedAndARefusedJobIsNeverRegistered) {
  JobManager manager(1, 2);
  Gate gate;
  const auto running = manager.submit(JobKind::plan, MotionGroup::arm, {}, gate.work());
  ASSERT_TRUE(running.ok());
  gate.entered.get_future().wait();  // the worker holds it: the queue is empty
  ASSERT_TRUE(manager.submit(JobKind::plan, MotionGroup::arm, {}, succeed()).ok());
  ASSERT_TRUE(manager.submit(JobKind::plan, MotionGroup::arm, {}, succeed()).ok());
  EXPECT_EQ(manager.queued(), 2u);
  const auto refused = manager.submit(JobKind::plan, MotionGroup::arm, {}, succeed());
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code(), ErrorCode::queue_full);
  EXPECT_EQ(manager.list().size(), 3u);
  gate.opened.set_value();
  manager.stop();
  EXPECT_EQ(running.value()->state(), JobState::succeeded);
}

TEST(JobManager, AJobCancelledWhileQueuedNeverRuns) {
  JobManager manager(1, 4);
  Gate gate;
  const auto first = manager.submit(JobKind::plan, MotionGroup::arm, {}, gate.work());
  gate.entered.get_future().wait();
  bool ran = false;
  const auto second = manager.submit(JobKind::plan, MotionGroup::base, {}, [&ran](jobs::Job& job) {
    ran = true;
    job.succeed({});
  });
  ASSERT_TRUE(second.ok());
  second.value()->request_cancel();
  std::promise<JobState> done;
  second.value()->on_finished([&done](const jobs::Job& job) { done.set_value(job.state()); });
  gate.opened.set_value();
  EXPECT_EQ(done.get_future().get(), JobState::canceled);
  EXPECT_FALSE(ran);
  EXPECT_EQ(second.value()->view().error, "canceled before it started");
}

TEST(JobManager, CancelReachesTheWorkThroughItsHandler) {
  int carried = 0;  // outlive the manager: stopping it cancels the jobs again
  int late = 0;
  JobManager manager(1, 4);
  const auto job = manager.add(JobKind::execute, MotionGroup::arm, {});
  job->set_on_cancel([&carried] { ++carried; });
  job->request_cancel();
  EXPECT_EQ(carried, 1);
  EXPECT_TRUE(job->cancel_requested());
  // A cancel that came first is carried as soon as the work says how.
  const auto early = manager.add(JobKind::execute, MotionGroup::base, {});
  early->request_cancel();
  early->set_on_cancel([&late] { ++late; });
  EXPECT_EQ(late, 1);
}

TEST(JobManager, DiscardForgetsAndFinishedJobsArePrunedOldestFirst) {
  JobManager manager(1, 4, 3);
  const auto discarded = manager.add(JobKind::execute, MotionGroup::arm, {});
  manager.discard(discarded->id());
  EXPECT_EQ(manager.find(discarded->id()), nullptr);
  const auto unfinished = manager.add(JobKind::execute, MotionGroup::arm, {});
  std::vector<jobs::JobPtr> done;
  for (int i = 0; i < 5; ++i) {
    auto job = manager.add(JobKind::execute, MotionGroup::arm, {});
    job->succeed({});
    done.push_back(job);
  }
  manager.add(JobKind::plan, MotionGroup::arm, {});    // registering prunes
  EXPECT_NE(manager.find(unfinished->id()), nullptr);  // unfinished jobs always stay
  EXPECT_EQ(manager.find(done[0]->id()), nullptr);
  EXPECT_EQ(manager.find(done[1]->id()), nullptr);
  EXPECT_NE(manager.find(done[4]->id()), nullptr);
}

TEST(JobManager, ListenersSeeNewJobsAndEveryChange) {
  JobManager manager(1, 4);
  std::vector<std::string> seen;
  manager.on_new_job([&seen](const jobs::JobPtr& job) { seen.push_back(job->id()); });
  const auto job = manager.add(JobKind::execute, MotionGroup::arm, {});
  ASSERT_EQ(seen, std::vector<std::string>{job->id()});
  std::vector<JobState> changes;
  job->on_change([&changes](const jobs::Job& j) { changes.push_back(j.state()); });
  job->start();
  job->set_progress(execution::ArmProgress{0.5, 0.01});
  job->fail("stopped");
  job->set_progress(execution::ArmProgress{0.9, 0.01});  // after the end: ignored
  EXPECT_EQ(changes,
            (std::vector<JobState>{JobState::running, JobState::running, JobState::failed}));
  EXPECT_EQ(job->view().error, "stopped");
}

TEST(JobManager, StopCancelsWhatIsQueuedAndRefusesNewWork) {
  auto manager = std::make_unique<JobManager>(1, 4);
  Gate gate;
  const auto running = manager->submit(JobKind::plan, MotionGroup::arm, {}, gate.work());
  gate.entered.get_future().wait();
  const auto queued = manager->submit(JobKind::plan, MotionGroup::arm, {}, succeed());
  std::thread opener([&gate] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    gate.opened.set_value();
  });
  manager->stop();
  opener.join();
  EXPECT_EQ(queued.value()->state(), JobState::canceled);
  const auto refused = manager->submit(JobKind::plan, MotionGroup::arm, {}, succeed());
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code(), ErrorCode::unavailable);
}

TEST(JobManager, APlannerPastItsBudgetIsAbandonedAndItsWorkerReplaced) {
  JobManager manager(1, 4);
  std::promise<void> release;
  auto released = release.get_future().share();
  // Work that ignores cancel and runs far past its 200 ms budget.
  const auto stuck = manager.submit(
      JobKind::plan, MotionGroup::arm, {}, [released](jobs::Job&) { released.wait(); },
      std::chrono::milliseconds(200));
  ASSERT_TRUE(stuck.ok());
  std::promise<JobState> next_state;
  const auto next = manager.submit(JobKind::plan, MotionGroup::arm, {}, succeed());
  next.value()->on_finished(
      [&next_state](const jobs::Job& job) { next_state.set_value(job.state()); });
  auto next_done = next_state.get_future();
  // The next job runs on the replacement worker while the stuck one is still stuck.
  ASSERT_EQ(next_done.wait_for(std::chrono::seconds(5)), std::future_status::ready);
  EXPECT_EQ(next_done.get(), JobState::succeeded);
  EXPECT_EQ(stuck.value()->state(), JobState::failed);
  EXPECT_NE(stuck.value()->view().error.find("budget"), std::string::npos);
  EXPECT_EQ(manager.abandoned(), 1u);
  EXPECT_EQ(manager.workers(), 1u);
  release.set_value();  // the abandoned thread ends by itself
}

TEST(JobManager, StopIsBoundedByAPlannerThatNeverStops) {
  // A planner that ignores its termination condition (once: a Dubins curve bug) must not hang
  // the server's shutdown: stop() gives up on it after the grace period and fails its job.
  auto manager = std::make_unique<JobManager>(1, 4);
  std::promise<void> entered;
  std::promise<void> release;
  auto released = release.get_future().share();
  const auto stuck = manager->submit(
      JobKind::plan, MotionGroup::arm, {},
      [&entered, released](jobs::Job&) {
        entered.set_value();
        released.wait();
      },
      std::chrono::hours(1));
  ASSERT_TRUE(stuck.ok());
  entered.get_future().wait();
  const auto started = std::chrono::steady_clock::now();
  manager->stop();
  const auto took = std::chrono::steady_clock::now() - started;
  EXPECT_GE(took, JobManager::kStopGrace - std::chrono::milliseconds(100));
  EXPECT_LT(took, JobManager::kStopGrace + std::chrono::seconds(2));
  EXPECT_EQ(stuck.value()->state(), JobState::failed);
  // The manager goes first, then the planner returns: the thread left running must not touch
  // the manager (it once locked its destroyed mutex). Under ASan any such touch is reported; the
  // sleep only gives the thread its chance to make one.
  manager.reset();
  release.set_value();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
}
