#pragma once
// The live OctoMap. Its thread owns the octomap::OcTree: at the configured rate it has the render
// thread draw a Kinect depth frame of the latest simulation state (with the robot's geometry at
// that state), removes the robot's own pixels and integrates the rest. After each change it
// publishes an immutable copy, so planners never read a tree that is being updated.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <octomap/OcTree.h>

#include "perception/kinect_settings.hpp"
#include "perception/octomap_integrator.hpp"
#include "render/render_service.hpp"
#include "sim/sim_loop.hpp"

namespace porthos::perception {

struct OctomapConfig {
  bool enabled = true;
  double rate_hz = 3.0;      // frames integrated per second of wall time
  double resolution = 0.03;  // m (the thesis's 3 cm)
  double prob_hit = 0.7;     // OctoMap's defaults
  double prob_miss = 0.4;
  double clamping_min = 0.1192;
  double clamping_max = 0.971;
  double max_range = 4.0;             // m
  double self_filter_padding = 0.03;  // m
};

// What planners and the API read: an immutable tree and the facts about it.
struct OctomapSnapshot {
  std::shared_ptr<const octomap::OcTree> tree;
  std::uint64_t version = 0;          // +1 per integrated frame or reset
  std::uint64_t frames = 0;           // frames integrated since the last reset
  double last_frame_sim_time = -1.0;  // sim time of the last integrated frame
  IntegrationResult last;             // the last frame's integration
  double mean_integration_ms = 0.0;
  std::size_t leaf_count = 0;
  std::size_t occupied_count = 0;
  std::size_t memory_bytes = 0;
  OctomapConfig config;
};
using OctomapSnapshotPtr = std::shared_ptr<const OctomapSnapshot>;

class OctomapService {
 public:
  // Past this size the tree takes no more frames until it is reset (or made coarser).
  static constexpr std::size_t kMaxTreeBytes = std::size_t{256} << 20;

  OctomapService(sim::SimLoop& sim, render::RenderService& renderer, KinectSettings& kinect,
                 OctomapConfig config = {});
  ~OctomapService();
  OctomapService(const OctomapService&) = delete;
  OctomapService& operator=(const OctomapService&) = delete;

  void start();
  void stop();

  OctomapSnapshotPtr latest() const;
  OctomapConfig config() const;

  using Done = std::function<void(std::optional<std::string> error, OctomapSnapshotPtr)>;
  // All run on the service's thread, in order; `done` is called there once the result is published.
  void configure(const OctomapConfig& config, Done done);  // a new resolution empties the tree
  void reset(Done done);
  // Integrates one frame of the current state now, whatever the rate or `enabled`.
  void integrate_now(Done done);

 private:
  enum class Action { configure, reset, integrate };
  struct Request {
    Action action;
    OctomapConfig config;
    Done done;
  };
  void post(Request request);
  void run();
  std::optional<std::string> integrate_once();
  void rebuild_tree();
  void publish();

  sim::SimLoop& sim_;
  render::RenderService& renderer_;
  KinectSettings& kinect_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Request> requests_;
  bool stopping_ = false;
  OctomapConfig config_;  // written by the service thread, read under mutex_
  OctomapSnapshotPtr snapshot_;

  // Service thread only.
  std::unique_ptr<octomap::OcTree> tree_;
  FrameIntegrator integrator_;
  std::uint64_t version_ = 0;
  std::uint64_t frames_ = 0;
  double total_ms_ = 0.0;
  double last_sim_time_ = -1.0;
  std::uint64_t last_step_ = UINT64_MAX;
  IntegrationResult last_;
  std::chrono::steady_clock::time_point last_warning_;

  std::thread thread_;
};

}  // namespace porthos::perception
