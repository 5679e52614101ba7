// The simulation thread: command queue, pause/step/resume, typed replies, snapshots, shutdown.

#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <thread>

#include "sim/command_checks.hpp"
#include "sim/sim_loop.hpp"
#include "test_support.hpp"

using namespace porthos;

namespace {

// Calls `post` with a reply and waits for it.
template <class T, class Post>
Result<T> await(Post post) {
  std::promise<Result<T>> promise;
  auto future = promise.get_future();
  post(sim::Reply<T>([&promise](Result<T> reply) { promise.set_value(std::move(reply)); }));
  return future.get();
}

// Waits (up to `timeout`) until `predicate` holds; false if it never did.
template <class Predicate>
bool eventually(Predicate predicate, std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (predicate()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return predicate();
}

}  // namespace

TEST(SimLoop, StepNeedsPauseAndAnswersAfterTheSteps) {
  sim::SimLoop loop(test::scene(), {1.0, false});
  loop.start();
  const auto refused = await<sim::StepReport>([&](auto done) { loop.step(10, std::move(done)); });
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code(), ErrorCode::not_paused);

  ASSERT_TRUE(await<sim::RunState>([&](auto done) { loop.pause(std::move(done)); }).value().paused);
  const auto before = loop.latest()->step;
  const auto reply = await<sim::StepReport>([&](auto done) { loop.step(250, std::move(done)); });
  ASSERT_TRUE(reply.ok());
  EXPECT_EQ(reply.value().step, before + 250);
  EXPECT_EQ(loop.latest()->step, before + 250);  // the snapshot is published before the reply
  EXPECT_TRUE(loop.latest()->paused);
}

TEST(SimLoop, PendingStepsAreBounded) {
  sim::SimLoop loop(test::scene(), {std::nullopt, true});
  std::vector<std::future<Result<sim::StepReport>>> replies;
  loop.start();
  std::promise<void> release;
  auto released = release.get_future().share();
  // Hold the simulation thread so every step request is queued before any runs.
  loop.tell([released](sim::Simulation&) { released.wait(); });
  for (int i = 0; i < 5; ++i) {
    auto promise = std::make_shared<std::promise<Result<sim::StepReport>>>();
    replies.push_back(promise->get_future());
    loop.step(sim::kMaxStepsPerRequest,
              [promise](Result<sim::StepReport> r) { promise->set_value(std::move(r)); });
  }
  release.set_value();
  int refused = 0;
  for (auto& reply : replies) {
    const auto r = reply.get();
    if (!r.ok()) {
      EXPECT_EQ(r.error().code(), ErrorCode::queue_full);
      ++refused;
    }
  }
  EXPECT_EQ(refused, 5 - sim::kMaxPendingSteps / sim::kMaxStepsPerRequest);
}

TEST(SimLoop, PausedSimulationDoesNotAdvance) {
  sim::SimLoop loop(test::scene(), {std::nullopt, true});
  loop.start();
  const auto t0 = loop.latest()->sim_time;
  // Commands run between steps; a paused loop runs none in between.
  for (int i = 0; i < 20; ++i) {
    const auto t = await<double>([&](auto done) {
      loop.call([](sim::Simulation& simulation) { return simulation.time(); }, std::move(done));
    });
    EXPECT_EQ(t.value(), t0);
  }
  await<sim::RunState>([&](auto done) { loop.resume(std::move(done)); });
  EXPECT_TRUE(eventually([&] { return loop.latest()->sim_time > t0; }));
}

TEST(SimLoop, CommandsRunOnTheSimulationThreadAndErrorsComeBack) {
  sim::SimLoop loop(test::scene(), {std::nullopt, true});
  loop.start();
  const auto caller = std::this_thread::get_id();
  const auto ok = await<bool>([&](auto done) {
    loop.call([caller](sim::Simulation&) { return std::this_thread::get_id() != caller; },
              std::move(done));
  });
  ASSERT_TRUE(ok.ok());
  EXPECT_TRUE(ok.value());
  const auto failed = await<Done>([&](auto done) {
    loop.call([](sim::Simulation&) -> Done { throw Error(ErrorCode::arm_busy, "busy"); },
              std::move(done));
  });
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.error().code(), ErrorCode::arm_busy);
  const auto crashed = await<Done>([&](auto done) {
    loop.call([](sim::Simulation&) -> Done { throw std::runtime_error("bug"); }, std::move(done));
  });
  ASSERT_FALSE(crashed.ok());
  EXPECT_EQ(crashed.error().code(), ErrorCode::internal);
}

TEST(SimLoop, ResetThroughTheLoopRestartsTheClock) {
  sim::SimLoop loop(test::scene(), {std::nullopt, false});
  loop.start();
  ASSERT_TRUE(eventually([&] { return loop.latest()->sim_time > 0.01; }));
  await<sim::RunState>([&](auto done) { loop.pause(std::move(done)); });
  EXPECT_GT(loop.latest()->sim_time, 0.0);
  await<Done>([&](auto done) {
    loop.call(
        [](sim::Simulation& simulation) {
          simulation.reset();
          return Done{};
        },
        std::move(done));
  });
  EXPECT_EQ(loop.latest()->sim_time, 0.0);
  EXPECT_EQ(loop.latest()->step, 0u);
}

TEST(SimLoop, StoppingAnswersQueuedCommandsAsUnavailable) {
  auto loop = std::make_unique<sim::SimLoop>(test::scene(), sim::LoopOptions{1.0, true});
  loop->stop();
  const auto reply = await<sim::RunState>([&](auto done) { loop->pause(std::move(done)); });
  ASSERT_FALSE(reply.ok());
  EXPECT_EQ(reply.error().code(), ErrorCode::unavailable);
  const auto call = await<int>(
      [&](auto done) { loop->call([](sim::Simulation&) { return 1; }, std::move(done)); });
  ASSERT_FALSE(call.ok());
  EXPECT_EQ(call.error().code(), ErrorCode::unavailable);
}
