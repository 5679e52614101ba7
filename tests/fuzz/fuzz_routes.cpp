// The server's real route table (routes::add_all_routes) over its real services, as
// porthos-server wires them: the model stepping in real time on its own thread, the renderer,
// the OctoMap, the planners, the tasks (not the WebSocket routes: they need the HTTP server).
// Each input is one request: the first byte picks the method, the rest is the target up to a
// newline, then the body. State carries over between inputs (paused, objects added, jobs,
// gains), as in a server that runs for days; a finding may need the inputs before it.
// Findings: a crash or a sanitizer report, a 5xx other than 503, an error body that is not the
// error JSON, a request answered twice, or one whose responder is dropped without an answer
// (the real server would answer that one 500 itself).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <spdlog/spdlog.h>
#include <boost/asio/thread_pool.hpp>

#include "fuzz_support.hpp"
#include "http/framing.hpp"
#include "http/router.hpp"
#include "model/mujoco_ptr.hpp"
#include "model/scene.hpp"
#include "porthos/planning/ompl_support.hpp"
#include "routes/routes.hpp"

using namespace porthos;

namespace {

// Set at exit: work still queued then is dropped unanswered, as at a server's shutdown.
std::atomic<bool> stopping{false};

// The services of porthos-server (server/main.cpp's App, without its HTTP server). Never
// destroyed: stop() (at exit) stops their threads in App::shutdown's order, and what is left
// of them stays for the process's end.
struct Server {
  model::ScenePtr scene = model::load_scene("table_can", PORTHOS_MJCF_DIR);
  sim::SimLoop sim{scene, {}};
  render::RenderService render{scene};
  perception::KinectSettings kinect;
  perception::OctomapService octomap{sim, render, kinect};
  jobs::JobManager jobs{1, 32};
  boost::asio::thread_pool validation{1};
  motion::MotionService motion{sim, octomap, jobs, validation};
  world::WorldManager world{sim, PORTHOS_MJCF_DIR};
  tasks::TaskRunner tasks{sim, motion, jobs};
  routes::Context context{sim, render, kinect, octomap, jobs, motion, validation, world};
  http::Router router;

  Server() {
    context.tasks = &tasks;
    routes::add_all_routes(router, context);
    sim.start();
    octomap.start();
  }

  void stop() {
    stopping = true;
    for (const auto& job : jobs.list()) {
      if (!jobs::finished(job->state())) job->request_cancel();
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (std::chrono::steady_clock::now() < deadline && !all_finished()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    tasks.stop();
    validation.stop();
    jobs.stop();
    sim.stop();
    for (const auto& job : jobs.list()) {
      if (!jobs::finished(job->state())) job->fail("the server stopped");
    }
    validation.join();
    octomap.stop();
    render.stop();
  }

  bool all_finished() const {
    const auto all = jobs.list();
    return std::all_of(all.begin(), all.end(),
                       [](const auto& job) { return jobs::finished(job->state()); });
  }
};

Server& server() {
  static Server& s = []() -> Server& {
    spdlog::set_level(spdlog::level::off);
    model::install_mujoco_handlers();
    planning::set_ompl_log_sink([](bool, const std::string&) {});
    auto* made = new Server;  // leaked on purpose: see Server
    std::atexit([] { server().stop(); });
    return *made;
  }();
  return s;
}

// One request's answer: given at most once; its responder may not be dropped without giving it.
// A finding prints the request (a late answer may come while another input runs).
class Answer {
 public:
  explicit Answer(std::string request) : request_(std::move(request)) {}
  ~Answer() {
    if (!given_ && !stopping) fail("the responder was dropped without an answer");
  }
  void give(const http::Response& response) {
    std::lock_guard lock(mutex_);
    if (given_) fail("answered twice");
    check(response);
    given_ = true;
    done_.notify_all();
  }
  // Waits a while: a plan with "wait" or a long step may answer later, through its own copy.
  void wait() {
    std::unique_lock lock(mutex_);
    done_.wait_for(lock, std::chrono::seconds(2), [this] { return given_; });
  }

 private:
  void check(const http::Response& response) const {
    if (response.status < 100 || response.status > 599 ||
        (response.status >= 500 && response.status != 503)) {
      fail("status " + std::to_string(response.status) + ": " + std::string(response.payload()));
    }
    if (response.status >= 400) {
      const auto body = nlohmann::json::parse(response.payload(), nullptr, false);
      if (body.is_discarded() || !body.contains("error") || !body["error"].contains("code") ||
          !body["error"]["code"].is_string()) {
        fail("not an error body: " + std::string(response.payload()));
      }
    }
  }
  [[noreturn]] void fail(const std::string& what) const {
    std::fprintf(stderr, "%s\nthe request: %s\n", what.c_str(), request_.c_str());
    std::abort();
  }

  std::string request_;
  std::mutex mutex_;
  std::condition_variable done_;
  bool given_ = false;
};

}  // namespace

// Loading the scene (its collision matrix) takes longer under ASan than a run may: done first.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  server();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto& s = server();
  if (size == 0) return 0;
  static constexpr std::size_t kTargetLimit = 16 * 1024;  // server.cpp's header limit
  static constexpr http::Method kMethods[] = {http::Method::get, http::Method::post,
                                              http::Method::put, http::Method::del,
                                              http::Method::options};
  const auto text = fuzz::text(data + 1, size - 1);
  const auto newline = text.find('\n');
  if (std::min(newline, text.size()) > kTargetLimit) return 0;  // the HTTP layer's 431
  http::Request request;
  request.method = kMethods[data[0] % std::size(kMethods)];
  try {
    http::parse_target(text.substr(0, newline), request);
  } catch (const Error&) {
    return 0;  // the HTTP layer answers it 400 before routing (fuzz_http covers that)
  }
  if (newline != std::string_view::npos) request.body = std::string(text.substr(newline + 1));
  // What the HTTP layer lets through: the route's media type and body limit.
  if (const auto* options = s.router.options(request.method, request.segments)) {
    if (request.body.size() > options->body_limit) return 0;
    request.content_type = options->body_type;
  }
  request.remote_address = "127.0.0.1";
  auto answer = std::make_shared<Answer>(std::string(http::to_string(request.method)) + " " +
                                         std::string(text));
  s.router.dispatch(request, [answer](http::Response response) { answer->give(response); });
  answer->wait();
  return 0;
}
