// porthos-server: simulates Porthos in MuJoCo and serves it over HTTP/JSON (see README.md).

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/thread_pool.hpp>

#include "http/server.hpp"
#include "jobs/job_manager.hpp"
#include "model/mujoco_ptr.hpp"
#include "model/scene.hpp"
#include "motion/motion_service.hpp"
#include "perception/kinect_settings.hpp"
#include "perception/octomap_service.hpp"
#include "porthos/planning/ompl_support.hpp"
#include "render/render_service.hpp"
#include "routes/routes.hpp"
#include "sim/command_checks.hpp"
#include "sim/sim_loop.hpp"
#include "tasks/task_runner.hpp"
#include "world/world_manager.hpp"

namespace {

using namespace porthos;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string host = "127.0.0.1";
  unsigned short port = 8080;
  std::string scene = "empty";
  std::string rtf = "1";
  std::string mjcf_dir = PORTHOS_MJCF_DIR;
  std::vector<std::string> scene_dirs;
  bool paused = false;
  bool no_octomap = false;
  int planning_workers = 1;
  int planning_queue = 32;
  double octomap_rate = 3.0;
  int http_threads = 2;
  std::string log_level = "info";
  std::string token;
  std::vector<std::string> allow_hosts;
  std::vector<std::string> allow_origins;
  std::size_t max_connections = 256;
  std::size_t max_connections_per_client = 64;
  std::size_t response_budget_mb = 256;
};

// Parses the command line; exits with CLI11's message on bad options.
std::optional<Options> parse_options(int argc, char** argv, int& exit_code) {
  Options o;
  CLI::App app{"Porthos simulation server: MuJoCo + HTTP/JSON"};
  app.add_option("--host", o.host, "address to listen on")->capture_default_str();
  app.add_option("--port", o.port, "TCP port (0 picks a free one)")->capture_default_str();
  app.add_option("--scene", o.scene, "scene name (mjcf/scenes/NAME.xml) or MJCF path")
      ->capture_default_str();
  app.add_option("--scene-dir", o.scene_dirs,
                 "directory a --scene path may be in (besides --mjcf-dir); repeatable");
  app.add_option("--rtf", o.rtf, "real-time factor, or 'max' for as fast as possible")
      ->capture_default_str();
  app.add_option("--mjcf-dir", o.mjcf_dir, "directory holding porthos.xml and scenes/")
      ->capture_default_str();
  app.add_flag("--paused", o.paused, "start with the simulation paused");
  app.add_flag("--no-octomap", o.no_octomap, "do not integrate the Kinect into the OctoMap");
  app.add_option("--octomap-rate", o.octomap_rate, "OctoMap frames per second")
      ->check(CLI::Range(0.1, 30.0))
      ->capture_default_str();
  app.add_option("--planning-workers", o.planning_workers,
                 "planning threads (the default leaves the simulation thread its core)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--planning-queue", o.planning_queue, "plan jobs waiting at most (429 beyond)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--http-threads", o.http_threads, "HTTP I/O threads")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--log-level", o.log_level, "trace|debug|info|warn|error")->capture_default_str();
  app.add_option("--token", o.token, "require 'Authorization: Bearer TOKEN' (all but /v1/health)")
      ->envname("PORTHOS_TOKEN");
  app.add_option("--allow-host", o.allow_hosts, "another Host name to answer to; repeatable");
  app.add_option("--allow-origin", o.allow_origins,
                 "an origin (https://example.org) whose pages may call; repeatable");
  app.add_option("--max-connections", o.max_connections, "open connections at most")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--max-connections-per-client", o.max_connections_per_client,
                 "open connections from one address at most")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--response-budget-mb", o.response_budget_mb,
                 "MiB of answers being written at once (slow readers get 503 beyond)")
      ->check(CLI::Range(1, 65536))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    exit_code = app.exit(error);
    return std::nullopt;
  }
  return o;
}

void configure_logging(const std::string& level) {
  // stdout carries only the "listening on" line; logs go to stderr.
  spdlog::set_default_logger(spdlog::stderr_color_mt("porthos"));
  spdlog::set_level(spdlog::level::from_str(level));
  model::install_mujoco_handlers();
  planning::set_ompl_log_sink([](bool error, const std::string& message) {
    if (error) {
      spdlog::error("ompl: {}", message);
    } else {
      spdlog::warn("ompl: {}", message);
    }
  });
}

std::optional<double> parse_rtf(const std::string& text) {
  if (text == "max") return std::nullopt;
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !(value > 0.0) || value > sim::kMaxRealTimeFactor) {
    throw std::invalid_argument("--rtf must be a number in (0, 1000] or 'max', got '" + text + "'");
  }
  return value;
}

bool is_loopback(const std::string& host) {
  return host == "127.0.0.1" || host == "::1" || host == "localhost";
}

// Refuses what the options must not combine: a network address without a token, a scene file
// outside the configured directories.
void check_options(const Options& o) {
  boost::system::error_code bad_address;
  boost::asio::ip::make_address(o.host, bad_address);
  if (bad_address) {
    throw std::invalid_argument("cannot listen on " + o.host + ": not an IP address");
  }
  if (!is_loopback(o.host) && o.token.empty()) {
    throw std::invalid_argument("listening on " + o.host +
                                " (not loopback) needs a token: anyone on the network could "
                                "drive the robot. Give --token or PORTHOS_TOKEN.");
  }
  const std::filesystem::path path = model::resolve_scene_path(o.scene, o.mjcf_dir);
  std::vector<std::filesystem::path> allowed = {o.mjcf_dir};
  allowed.insert(allowed.end(), o.scene_dirs.begin(), o.scene_dirs.end());
  std::error_code error;
  const auto file = std::filesystem::weakly_canonical(path, error);
  for (const auto& dir : allowed) {
    const auto root = std::filesystem::weakly_canonical(dir, error);
    const auto relative = file.lexically_relative(root);
    if (!relative.empty() && *relative.begin() != "..") return;
  }
  throw std::invalid_argument("scene '" + o.scene + "' is outside --mjcf-dir " + o.mjcf_dir +
                              " (add its directory with --scene-dir)");
}

// The running server: every service, in the order they start (and the reverse of their stop).
class App {
 public:
  App(const Options& options, const model::ScenePtr& scene, std::optional<double> rtf)
      : options_(options),
        scene_(scene),
        sim_(scene, {rtf, options.paused}),
        render_(scene),
        octomap_(sim_, render_, kinect_, octomap_config(options)),
        jobs_(options.planning_workers, options.planning_queue),
        motion_(sim_, octomap_, jobs_, validation_),
        world_(sim_, options.mjcf_dir),
        context_{sim_, render_, kinect_, octomap_, jobs_, motion_, validation_, world_},
        io_(options.http_threads) {
    live_ = std::make_shared<routes::LiveHub>(io_.get_executor(), sim_, jobs_, octomap_);
    live_->start();
    context_.live = live_.get();
    context_.tasks = &tasks_;
    routes::add_all_routes(router_, context_);
    http::ServerOptions server;
    server.host = options.host;
    server.port = options.port;
    server.access.token = options.token;
    server.access.origins = options.allow_origins;
    server.extra_hosts = options.allow_hosts;
    server.max_sessions = options.max_connections;
    server.max_sessions_per_client = options.max_connections_per_client;
    server.response_budget = options.response_budget_mb << 20;
    try {
      server_ = std::make_unique<http::HttpServer>(io_, server, router_);
    } catch (const std::exception& error) {
      throw std::runtime_error("cannot listen on " + options.host + ":" +
                               std::to_string(options.port) + ": " + error.what());
    }
  }

  int run() {
    sim_.start();
    octomap_.start();
    server_->start();
    boost::asio::signal_set signals(io_, SIGINT, SIGTERM);
    signals.async_wait([this](const boost::system::error_code& ec, int signal) {
      if (ec) return;
      spdlog::info("signal {}: shutting down", signal);
      std::lock_guard lock(stop_mutex_);
      stop_requested_ = true;
      stop_cv_.notify_all();
    });
    std::cout << "listening on http://" << options_.host << ":" << server_->port() << std::endl;
    spdlog::info("scene '{}' ({}), rtf {}{}", scene_->name, scene_->path.string(), options_.rtf,
                 options_.token.empty() ? "" : ", token required");
    // Keeps the I/O threads up while no socket has an operation pending (a request waiting for
    // its job, the acceptor closed at shutdown): their answers still have to be written.
    auto work = boost::asio::make_work_guard(io_);
    std::vector<std::thread> threads;
    threads.reserve(options_.http_threads);
    for (int i = 0; i < options_.http_threads; ++i) threads.emplace_back([this] { serve(); });
    {
      std::unique_lock lock(stop_mutex_);
      stop_cv_.wait(lock, [this] { return stop_requested_; });
    }
    shutdown();
    work.reset();
    io_.stop();
    for (auto& thread : threads) thread.join();
    spdlog::info("stopped");
    return 0;
  }

 private:
  // One I/O thread. Handlers catch what they expect; an exception that still escapes one costs
  // that request, not the server: the thread logs it and serves on (Asio's run() may be resumed).
  void serve() {
    for (;;) {
      try {
        io_.run();
        return;
      } catch (const std::exception& error) {
        spdlog::error("an I/O handler failed: {}; serving on", error.what());
      } catch (...) {
        spdlog::error("an I/O handler failed with a non-standard exception; serving on");
      }
    }
  }

  static perception::OctomapConfig octomap_config(const Options& options) {
    perception::OctomapConfig config;
    config.enabled = !options.no_octomap;
    config.rate_hz = options.octomap_rate;
    return config;
  }

  // Stops taking work, cancels what runs (the robot brakes), lets waiting clients get their
  // answers, then stops the services; bounded to a few seconds in all.
  void shutdown() {
    server_->stop();
    for (const auto& job : jobs_.list()) {
      if (!jobs::finished(job->state())) job->request_cancel();
    }
    wait_until(
        [this] {
          const auto all = jobs_.list();
          return std::all_of(all.begin(), all.end(),
                             [](const auto& job) { return jobs::finished(job->state()); });
        },
        std::chrono::seconds(2));
    tasks_.stop();  // its thread waits for the jobs it started, canceled above
    validation_.stop();
    jobs_.stop();
    sim_.stop();  // an execution still braking is answered as failed from here
    for (const auto& job : jobs_.list()) {
      if (!jobs::finished(job->state())) job->fail("the server stopped");
    }
    wait_until([this] { return server_->stats().sessions == 0; }, std::chrono::seconds(2));
    validation_.join();
    octomap_.stop();
    render_.stop();
  }

  template <class Done>
  static void wait_until(Done done, std::chrono::milliseconds limit) {
    const auto deadline = Clock::now() + limit;
    while (!done() && Clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  const Options& options_;
  model::ScenePtr scene_;
  sim::SimLoop sim_;
  render::RenderService render_;
  perception::KinectSettings kinect_;
  perception::OctomapService octomap_;
  jobs::JobManager jobs_;
  boost::asio::thread_pool validation_{1};
  motion::MotionService motion_;
  world::WorldManager world_;
  tasks::TaskRunner tasks_{sim_, motion_, jobs_};
  routes::Context context_;
  http::Router router_;
  boost::asio::io_context io_;
  // After io_, so destroyed before it: its timer and strand belong to io_ (connections that
  // still hold it let it go as io_'s pending handlers are destroyed).
  std::shared_ptr<routes::LiveHub> live_;
  std::unique_ptr<http::HttpServer> server_;
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stop_requested_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  int exit_code = 0;
  const auto options = parse_options(argc, argv, exit_code);
  if (!options) return exit_code;
  configure_logging(options->log_level);
  std::unique_ptr<App> app;
  try {
    check_options(*options);
    const auto rtf = parse_rtf(options->rtf);
    const auto scene = model::load_scene(options->scene, options->mjcf_dir);
    if (!scene->compiler_warnings.empty()) spdlog::warn("scene: {}", scene->compiler_warnings);
    app = std::make_unique<App>(*options, scene, rtf);
  } catch (const std::exception& error) {
    spdlog::error("{}", error.what());
    return 2;
  }
  return app->run();
}
