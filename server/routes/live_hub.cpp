#include "routes/live_hub.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <spdlog/spdlog.h>
#include <boost/asio/post.hpp>

#include "routes/foxglove_messages.hpp"
#include "routes/job_views.hpp"
#include "routes/json_views.hpp"

namespace porthos::routes {

const mjData& LiveKinematics::pose(const sim::StateSnapshot& snapshot) {
  const auto& model = *snapshot.scene->model;
  if (scene_ != snapshot.scene || !data_) {  // a rebuilt scene has another model
    scene_ = snapshot.scene;
    data_ = model::make_data(model);
  }
  const std::size_t n = std::min<std::size_t>(snapshot.qpos.size(), model.nq);
  std::copy_n(snapshot.qpos.begin(), n, data_->qpos);
  mj_kinematics(&model, data_.get());
  return *data_;
}

LiveFrame::LiveFrame(sim::SnapshotPtr snapshot, LiveKinematics& kinematics,
                     const perception::OctomapService* octomap,
                     std::shared_ptr<const Path> plan_path)
    : snapshot_(std::move(snapshot)),
      kinematics_(kinematics),
      octomap_(octomap),
      plan_path_(std::move(plan_path)) {}

std::uint64_t LiveFrame::timestamp_ns() const {
  return static_cast<std::uint64_t>(std::llround(std::max(snapshot_->sim_time, 0.0) * 1e9));
}

const mjData& LiveFrame::posed() { return kinematics_.pose(*snapshot_); }

const std::string& LiveFrame::state_message() {
  if (!state_) {
    const nlohmann::json message = {{"topic", "state"},
                                    {"data", state_json(*snapshot_, *snapshot_->scene)}};
    state_ = message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  return *state_;
}

const std::string& LiveFrame::transforms() {
  if (!transforms_) transforms_ = transforms_json(*snapshot_, *snapshot_->scene->model, posed());
  return *transforms_;
}

const std::string& LiveFrame::joint_states() {
  if (!joint_states_) joint_states_ = joint_states_json(*snapshot_);
  return *joint_states_;
}

const std::string& LiveFrame::scene() {
  if (!scene_) {
    static const Path kNone;
    scene_ =
        scene_update_json(*snapshot_, *snapshot_->scene->model, plan_path_ ? *plan_path_ : kNone);
  }
  return *scene_;
}

const perception::OctomapSnapshotPtr& LiveFrame::map() {
  if (!map_) map_ = octomap_ != nullptr ? octomap_->latest() : nullptr;
  return *map_;
}

std::uint64_t LiveFrame::octomap_version() { return map() ? map()->version : 0; }

const std::string& LiveFrame::octomap() {
  if (!octomap_message_) {
    octomap_message_ =
        octomap_update_json(map() ? map()->tree.get() : nullptr, snapshot_->sim_time);
  }
  return *octomap_message_;
}

LiveHub::LiveHub(const boost::asio::any_io_executor& executor, sim::SimLoop& sim,
                 jobs::JobManager& jobs, const perception::OctomapService& octomap)
    : strand_(boost::asio::make_strand(executor)),
      timer_(strand_),
      sim_(sim),
      jobs_(jobs),
      octomap_(octomap) {}

void LiveHub::start() {
  std::weak_ptr<LiveHub> weak = shared_from_this();
  jobs_.on_new_job([weak](const jobs::JobPtr& job) {
    auto hub = weak.lock();
    if (!hub) return;
    hub->on_job(*job, "created");
    job->on_change([weak](const jobs::Job& changed) {
      if (auto hub = weak.lock()) {
        const auto state = changed.state();
        hub->on_job(changed,
                    state == jobs::JobState::running ? "progress" : std::string(to_string(state)));
      }
    });
  });
}

namespace {

// The path a succeeded plan's result draws: the gripper's (arm, whole body: the base's motion
// included) or the base's, world frame.
std::shared_ptr<const LiveFrame::Path> plan_path(const jobs::JobResult& result) {
  auto path = std::make_shared<LiveFrame::Path>();
  if (const auto* arm = std::get_if<std::shared_ptr<const planning::ArmPlanResult>>(&result)) {
    for (const auto& p : (*arm)->ee_path) path->push_back({p.x(), p.y(), p.z()});
  } else if (const auto* whole =
                 std::get_if<std::shared_ptr<const planning::WholeBodyPlanResult>>(&result)) {
    for (const auto& p : (*whole)->ee_path) path->push_back({p.x(), p.y(), p.z()});
  } else if (const auto* base =
                 std::get_if<std::shared_ptr<const planning::BasePlanResult>>(&result)) {
    for (const auto& p : (*base)->dense) path->push_back({p.x, p.y, 0.02});
  }
  return path->empty() ? nullptr : path;
}

}  // namespace

void LiveHub::on_job(const jobs::Job& job, const std::string& event) {
  const auto view = job.view();
  if (view.kind == jobs::JobKind::plan && view.state == jobs::JobState::succeeded) {
    if (auto path = plan_path(view.result)) {
      std::lock_guard lock(mutex_);
      plan_path_ = std::move(path);
    }
  }
  const auto subscribers = current();
  if (subscribers.empty()) return;  // nothing serialised for nobody
  JobEvent out;
  out.job = job.id();
  const bool first_run = std::holds_alternative<std::monostate>(view.progress);
  out.event = event == "progress" && first_run ? "running" : event;
  out.final = jobs::finished(view.state);
  out.timestamp_ns =
      static_cast<std::uint64_t>(std::llround(std::max(sim_.latest()->sim_time, 0.0) * 1e9));
  out.job_summary =
      job_summary_json(view).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  out.data = R"({"event":")" + out.event + R"(","job":)" + out.job_summary + "}";
  for (const auto& subscriber : subscribers) subscriber->job_event(out);
}

void LiveHub::add(const std::shared_ptr<LiveSubscriber>& subscriber) {
  {
    std::lock_guard lock(mutex_);
    std::erase_if(subscribers_, [](const auto& weak) { return weak.expired(); });
    subscribers_.push_back(subscriber);
  }
  reschedule();
}

double LiveHub::checked_rate(double rate) {
  const double max = 1.0 / kMinPeriod;
  if (!std::isfinite(rate) || rate <= 0.0 || rate > max) {
    std::ostringstream why;
    why << "rate must be in (0, " << max << "] Hz, got " << rate;
    throw Error(ErrorCode::out_of_range, why.str());
  }
  return rate;
}

http::WebSocketHandlers LiveHub::connect(const std::shared_ptr<LiveSubscriber>& subscriber) {
  add(subscriber);
  http::WebSocketHandlers handlers;
  handlers.on_message = [subscriber, hub = shared_from_this()](std::string_view text, bool binary) {
    subscriber->on_message(text, binary);
    hub->reschedule();
  };
  handlers.on_close = [subscriber, hub = shared_from_this()] { hub->remove(subscriber.get()); };
  return handlers;
}

void LiveHub::remove(const LiveSubscriber* subscriber) {
  std::lock_guard lock(mutex_);
  std::erase_if(subscribers_, [subscriber](const auto& weak) {
    const auto strong = weak.lock();
    return !strong || strong.get() == subscriber;
  });
}

std::size_t LiveHub::subscribers() const {
  std::lock_guard lock(mutex_);
  return subscribers_.size();
}

std::vector<std::shared_ptr<LiveSubscriber>> LiveHub::current() const {
  std::vector<std::shared_ptr<LiveSubscriber>> out;
  std::lock_guard lock(mutex_);
  for (const auto& weak : subscribers_) {
    if (auto strong = weak.lock()) out.push_back(std::move(strong));
  }
  return out;
}

void LiveHub::reschedule() {
  boost::asio::post(strand_, [weak = weak_from_this()] {
    if (auto hub = weak.lock(); hub && !hub->ticking_) hub->schedule();
  });
}

// On the strand: the next tick at the fastest subscriber's period, none while nobody wants one.
void LiveHub::schedule() {
  double period = 0.0;
  for (const auto& subscriber : current()) {
    const double p = subscriber->period();
    if (p > 0.0 && (period == 0.0 || p < period)) period = p;
  }
  if (period == 0.0) {
    ticking_ = false;
    return;
  }
  // On a fixed grid from the previous tick, so the rate does not drift by the tick's own work.
  const auto step = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(std::max(period, kMinPeriod)));
  const auto now = std::chrono::steady_clock::now();
  next_tick_ = ticking_ ? std::max(next_tick_ + step, now) : now + step;
  ticking_ = true;
  timer_.expires_at(next_tick_);
  timer_.async_wait([weak = weak_from_this()](const boost::system::error_code& error) {
    if (error) return;
    if (auto hub = weak.lock()) hub->tick();
  });
}

void LiveHub::tick() {
  const auto subscribers = current();
  if (!subscribers.empty()) {
    std::shared_ptr<const LiveFrame::Path> path;
    {
      std::lock_guard lock(mutex_);
      path = plan_path_;
    }
    LiveFrame frame(sim_.latest(), kinematics_, &octomap_, std::move(path));
    const double now =
        std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    for (const auto& subscriber : subscribers) {
      try {
        subscriber->tick(frame, now);
      } catch (const std::exception& error) {
        spdlog::warn("live stream subscriber failed: {}", error.what());
      }
    }
  }
  schedule();
}

}  // namespace porthos::routes
