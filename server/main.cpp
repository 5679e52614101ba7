// porthos-server: simulates Porthos in MuJoCo and serves it over HTTP/JSON (see README.md).

#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/thread_pool.hpp>

#include "http/server.hpp"
#include "jobs/job_manager.hpp"
#include "motion/motion_service.hpp"
#include "perception/kinect_settings.hpp"
#include "perception/octomap_service.hpp"
#include "porthos/planning/ompl_support.hpp"
#include "render/render_service.hpp"
#include "routes/routes.hpp"
#include "sim/command_checks.hpp"
#include "sim/sim_loop.hpp"
#include "world/world_manager.hpp"

namespace {

struct Options {
  std::string host = "127.0.0.1";
  unsigned short port = 8080;
  std::string scene = "empty";
  std::string rtf = "1";
  std::string mjcf_dir = PORTHOS_MJCF_DIR;
  bool paused = false;
  bool no_octomap = false;
  int planning_workers = 1;
  int planning_queue = 32;
  double octomap_rate = 3.0;
  int http_threads = 2;
  std::string log_level = "info";
};

std::optional<double> parse_rtf(const std::string& text) {
  if (text == "max") return std::nullopt;
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !(value > 0.0) ||
      value > porthos::sim::kMaxRealTimeFactor) {
    throw std::invalid_argument("--rtf must be a number in (0, 1000] or 'max', got '" + text + "'");
  }
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app{"Porthos simulation server: MuJoCo + HTTP/JSON"};
  app.add_option("--host", options.host, "address to listen on")->capture_default_str();
  app.add_option("--port", options.port, "TCP port (0 picks a free one)")->capture_default_str();
  app.add_option("--scene", options.scene, "scene name (mjcf/scenes/NAME.xml) or MJCF path")
      ->capture_default_str();
  app.add_option("--rtf", options.rtf, "real-time factor, or 'max' for as fast as possible")
      ->capture_default_str();
  app.add_option("--mjcf-dir", options.mjcf_dir, "directory holding porthos.xml and scenes/")
      ->capture_default_str();
  app.add_flag("--paused", options.paused, "start with the simulation paused");
  app.add_flag("--no-octomap", options.no_octomap, "do not integrate the Kinect into the OctoMap");
  app.add_option("--octomap-rate", options.octomap_rate, "OctoMap frames per second")
      ->check(CLI::Range(0.1, 30.0))
      ->capture_default_str();
  app.add_option("--planning-workers", options.planning_workers,
                 "planning threads (the default leaves the simulation thread its core)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--planning-queue", options.planning_queue,
                 "plan jobs waiting at most (429 beyond)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--http-threads", options.http_threads, "HTTP I/O threads")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--log-level", options.log_level, "trace|debug|info|warn|error")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  // stdout carries only the "listening on" line; logs go to stderr.
  auto logger = spdlog::stderr_color_mt("porthos");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(options.log_level));
  porthos::model::install_mujoco_handlers();
  porthos::planning::set_ompl_log_sink([](bool error, const std::string& message) {
    if (error) {
      spdlog::error("ompl: {}", message);
    } else {
      spdlog::warn("ompl: {}", message);
    }
  });

  std::optional<double> rtf;
  porthos::model::ScenePtr scene;
  try {
    rtf = parse_rtf(options.rtf);
    scene = porthos::model::load_scene(options.scene, options.mjcf_dir);
  } catch (const std::exception& error) {
    spdlog::error("{}", error.what());
    return 2;
  }
  if (!scene->compiler_warnings.empty()) spdlog::warn("scene: {}", scene->compiler_warnings);

  porthos::sim::SimLoop sim(scene, {rtf, options.paused});
  porthos::render::RenderService render(scene);
  porthos::perception::KinectSettings kinect;
  porthos::perception::OctomapConfig octomap_config;
  octomap_config.enabled = !options.no_octomap;
  octomap_config.rate_hz = options.octomap_rate;
  porthos::perception::OctomapService octomap(sim, render, kinect, octomap_config);
  porthos::jobs::JobManager jobs(options.planning_workers, options.planning_queue);
  boost::asio::thread_pool validation(1);
  porthos::motion::MotionService motion(sim, octomap, jobs, validation);
  porthos::world::WorldManager world(sim, options.mjcf_dir);
  porthos::routes::Context context{sim, render, kinect, octomap, jobs, motion, validation, world};
  porthos::http::Router router;
  porthos::routes::add_meta_routes(router, context);
  porthos::routes::add_state_routes(router, context);
  porthos::routes::add_command_routes(router, context);
  porthos::routes::add_sim_routes(router, context);
  porthos::routes::add_render_routes(router, context);
  porthos::routes::add_octomap_routes(router, context);
  porthos::routes::add_plan_routes(router, context);
  porthos::routes::add_execute_routes(router, context);
  porthos::routes::add_scene_routes(router, context);

  boost::asio::io_context io(options.http_threads);
  std::unique_ptr<porthos::http::HttpServer> server;
  try {
    server = std::make_unique<porthos::http::HttpServer>(io, options.host, options.port, router);
  } catch (const std::exception& error) {
    spdlog::error("cannot listen on {}:{}: {}", options.host, options.port, error.what());
    return 2;
  }
  sim.start();
  octomap.start();
  server->start();

  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int signal) {
    if (ec) return;
    spdlog::info("signal {}: shutting down", signal);
    server->stop();
    validation.stop();
    jobs.stop();
    octomap.stop();
    render.stop();
    sim.stop();
    io.stop();
  });

  std::cout << "listening on http://" << options.host << ":" << server->port() << std::endl;
  spdlog::info("scene '{}' ({}), rtf {}", scene->name, scene->path.string(), options.rtf);

  std::vector<std::thread> threads;
  for (int i = 1; i < options.http_threads; ++i) threads.emplace_back([&io] { io.run(); });
  io.run();
  for (auto& thread : threads) thread.join();
  validation.join();
  jobs.stop();
  octomap.stop();
  render.stop();
  sim.stop();
  spdlog::info("stopped");
  return 0;
}
