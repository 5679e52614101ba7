// The simulation thread: command queue, pause/step/resume, replies, snapshots, shutdown.

#include <gtest/gtest.h>

#include <future>

#include "sim/sim_loop.hpp"
#include "test_support.hpp"

using namespace porthos;

namespace {

// Posts through `post` and waits for the reply.
template <class Post>
sim::CommandReply await(Post post) {
  std::promise<sim::CommandReply> promise;
  auto future = promise.get_future();
  post([&promise](sim::CommandReply reply) { promise.set_value(std::move(reply)); });
  return future.get();
}

}  // namespace

TEST(SimLoop, StepNeedsPauseAndAnswersAfterTheSteps) {
  sim::SimLoop loop(test::scene(), {1.0, false});
  loop.start();
  const auto refused = await([&](sim::ReplyFn done) { loop.step(10, std::move(done)); });
  ASSERT_TRUE(refused.error.has_value());
  EXPECT_EQ(refused.error->status(), 409);

  await([&](sim::ReplyFn done) { loop.pause(std::move(done)); });
  const auto before = loop.latest()->step;
  const auto reply = await([&](sim::ReplyFn done) { loop.step(250, std::move(done)); });
  ASSERT_FALSE(reply.error.has_value());
  EXPECT_EQ(reply.body["step"].get<std::uint64_t>(), before + 250);
  EXPECT_EQ(loop.latest()->step, before + 250);  // the snapshot is published before the reply
  EXPECT_TRUE(loop.latest()->paused);
}

TEST(SimLoop, PausedSimulationDoesNotAdvance) {
  sim::SimLoop loop(test::scene(), {std::nullopt, true});
  loop.start();
  const auto t0 = loop.latest()->sim_time;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(loop.latest()->sim_time, t0);
  await([&](sim::ReplyFn done) { loop.resume(std::move(done)); });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_GT(loop.latest()->sim_time, t0);
}

TEST(SimLoop, CommandsRunOnTheSimulationThreadAndErrorsComeBack) {
  sim::SimLoop loop(test::scene(), {std::nullopt, true});
  loop.start();
  const auto ok = await([&](sim::ReplyFn done) {
    loop.submit([](sim::Simulation& simulation) { return nlohmann::json{{"t", simulation.time()}}; },
                std::move(done));
  });
  EXPECT_FALSE(ok.error.has_value());
  EXPECT_TRUE(ok.body.contains("t"));
  const auto failed = await([&](sim::ReplyFn done) {
    loop.submit([](sim::Simulation&) -> nlohmann::json { throw api::conflict("busy"); },
                std::move(done));
  });
  ASSERT_TRUE(failed.error.has_value());
  EXPECT_EQ(failed.error->status(), 409);
}

TEST(SimLoop, ResetThroughTheLoopRestartsTheClock) {
  sim::SimLoop loop(test::scene(), {std::nullopt, false});
  loop.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  await([&](sim::ReplyFn done) { loop.pause(std::move(done)); });
  EXPECT_GT(loop.latest()->sim_time, 0.0);
  await([&](sim::ReplyFn done) {
    loop.submit([](sim::Simulation& simulation) {
      simulation.reset();
      return nlohmann::json::object();
    }, std::move(done));
  });
  EXPECT_EQ(loop.latest()->sim_time, 0.0);
  EXPECT_EQ(loop.latest()->step, 0u);
}

TEST(SimLoop, StoppingAnswersQueuedCommandsWith503) {
  auto loop = std::make_unique<sim::SimLoop>(test::scene(), sim::LoopOptions{1.0, true});
  loop->stop();
  const auto reply = await([&](sim::ReplyFn done) { loop->pause(std::move(done)); });
  ASSERT_TRUE(reply.error.has_value());
  EXPECT_EQ(reply.error->status(), 503);
}
