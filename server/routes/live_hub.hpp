#pragma once
// The live view's publisher: WebSocket subscribers (GET /v1/stream, the Foxglove route) register
// here. One timer on an I/O strand ticks at the fastest rate any subscriber asks for; each tick
// reads the latest simulation snapshot once, and each message form (the state document, the
// transforms, ...) is serialised at most once per tick, and only when a due subscriber wants it:
// nothing is serialised for a topic nobody subscribes to. Job events (created, running, progress,
// finished) are serialised once and handed to every subscriber as they happen.
//
// Thread ownership: the hub's strand owns the frames and their kinematics mjData; subscribers are
// called on it for ticks, and on the job's thread for job events.

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>

#include "http/websocket.hpp"
#include "jobs/job_manager.hpp"
#include "model/mujoco_ptr.hpp"
#include "perception/octomap_service.hpp"
#include "sim/sim_loop.hpp"

namespace porthos::routes {

// Body poses of a snapshot (mj_kinematics on a private mjData).
class LiveKinematics {
 public:
  // Poses `snapshot`'s qpos; the model is the snapshot's scene's.
  const mjData& pose(const sim::StateSnapshot& snapshot);

 private:
  model::ScenePtr scene_;
  model::DataPtr data_;
};

// One tick's state and its serialised forms, each built on first use.
class LiveFrame {
 public:
  using Path = std::vector<std::array<double, 3>>;  // m, world frame
  LiveFrame(sim::SnapshotPtr snapshot, LiveKinematics& kinematics,
            const perception::OctomapService* octomap, std::shared_ptr<const Path> plan_path);

  const sim::StateSnapshot& snapshot() const { return *snapshot_; }
  const sim::SnapshotPtr& snapshot_ptr() const { return snapshot_; }
  std::uint64_t timestamp_ns() const;  // the snapshot's simulated time
  const std::string& state_message();  // {"topic":"state","data":<the /v1/state document>}
  const std::string& transforms();     // foxglove.FrameTransforms
  const std::string& joint_states();   // porthos.JointState
  const std::string& scene();          // foxglove.SceneUpdate: robot and world geometry
  const std::string& octomap();        // foxglove.SceneUpdate: occupied voxels
  std::uint64_t octomap_version();     // changes with every integrated frame or reset

 private:
  const mjData& posed();
  const perception::OctomapSnapshotPtr& map();

  sim::SnapshotPtr snapshot_;
  LiveKinematics& kinematics_;
  const perception::OctomapService* octomap_;
  std::shared_ptr<const Path> plan_path_;
  std::optional<perception::OctomapSnapshotPtr> map_;
  std::optional<std::string> state_, transforms_, joint_states_, scene_, octomap_message_;
};

struct JobEvent {
  std::string job;    // id
  std::string event;  // created, running, progress, succeeded, failed, canceled
  bool final = false;
  std::uint64_t timestamp_ns = 0;  // simulated time
  std::string job_summary;         // JSON: the job as GET /v1/jobs lists it
  std::string data;                // JSON: {"event": ..., "job": <job_summary>}
};

class LiveSubscriber {
 public:
  virtual ~LiveSubscriber() = default;
  // s between the messages it wants now (0: no state topic at the moment).
  virtual double period() const = 0;
  // On the hub's strand, every tick; the subscriber decides whether it is due.
  virtual void tick(LiveFrame& frame, double now) = 0;
  // On the thread that changed the job.
  virtual void job_event(const JobEvent& event) = 0;
  // A message from the subscriber's client, on its connection's strand.
  virtual void on_message(std::string_view text, bool binary) = 0;
};

class LiveHub : public std::enable_shared_from_this<LiveHub> {
 public:
  static constexpr double kMinPeriod = 0.002;  // s: the simulation's step

  // `rate` (Hz) when a subscriber may ask for it, (0, 1 / kMinPeriod]; else Error out_of_range.
  static double checked_rate(double rate);

  LiveHub(const boost::asio::any_io_executor& executor, sim::SimLoop& sim, jobs::JobManager& jobs,
          const perception::OctomapService& octomap);
  // Hooks the job manager (call once, after construction: it needs shared_from_this).
  void start();

  void add(const std::shared_ptr<LiveSubscriber>& subscriber);
  // Adds `subscriber` for a WebSocket connection's life: the handlers pass its client's messages
  // on (then re-read the rates) and remove it on close.
  http::WebSocketHandlers connect(const std::shared_ptr<LiveSubscriber>& subscriber);
  void remove(const LiveSubscriber* subscriber);
  // Re-reads the subscribers' periods (after one changed its rate or topics).
  void reschedule();
  std::size_t subscribers() const;

 private:
  void on_job(const jobs::Job& job, const std::string& event);
  void schedule();
  void tick();
  std::vector<std::shared_ptr<LiveSubscriber>> current() const;

  boost::asio::strand<boost::asio::any_io_executor> strand_;
  boost::asio::steady_timer timer_;
  sim::SimLoop& sim_;
  jobs::JobManager& jobs_;
  const perception::OctomapService& octomap_;
  LiveKinematics kinematics_;  // the strand's
  // The latest succeeded plan's gripper path (arm) or base path, for /scene (mutex_).
  std::shared_ptr<const LiveFrame::Path> plan_path_;
  bool ticking_ = false;  // the strand's
  std::chrono::steady_clock::time_point next_tick_;
  mutable std::mutex mutex_;
  std::vector<std::weak_ptr<LiveSubscriber>> subscribers_;
};

}  // namespace porthos::routes
