// GET /v1/foxglove: the server side of the Foxglove WebSocket protocol (subprotocol
// foxglove.websocket.v1, JSON message encoding with JSON Schemas), so Foxglove and Lichtblick can
// open the live robot. On connection: serverInfo (capability "time": message times are simulated
// time), then one advertise of every channel (foxglove_messages.hpp). Clients subscribe and
// unsubscribe; each subscribed channel's messages go out as binary Message Data frames with the
// subscription id and the simulated time. /tf and /joint_states follow the `rate` (Hz, default 50),
// /scene is sent on subscription and every second, /octomap whenever the map changes (at most
// twice a second), /jobs as jobs change. /kinect/rgb, /kinect/depth and /kinect/calibration
// follow `image_rate` (Hz, default 5): the Kinect is rendered on the render thread only while a
// client subscribes to one of them, one frame at a time per client (a slow renderer lowers the
// rate, it never queues frames).

#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include "perception/kinect_settings.hpp"
#include "porthos/api/json_input.hpp"
#include "porthos/api/query_input.hpp"
#include "render/render_service.hpp"
#include "routes/foxglove_images.hpp"
#include "routes/foxglove_messages.hpp"
#include "routes/live_hub.hpp"
#include "routes/routes.hpp"

namespace porthos::routes {

namespace {

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr double kDefaultRate = 50.0;
constexpr double kDefaultImageRate = 5.0;  // Hz
constexpr double kMaxImageRate = 30.0;     // Hz: the Kinect's
constexpr double kScenePeriod = 1.0;       // s
constexpr double kOctomapPeriod = 0.5;     // s, at most
constexpr double kSlowPeriod = 0.1;        // s: ticks when only slow channels are subscribed

using nlohmann::json;

std::string dump(const json& value) {
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

void put_le(std::string& out, std::uint64_t value, int bytes) {
  for (int k = 0; k < bytes; ++k) out.push_back(static_cast<char>((value >> (8 * k)) & 0xff));
}

// Opcode 0x01: subscription id (uint32 LE), receive time (uint64 LE ns), payload.
std::string message_data(std::uint32_t subscription, std::uint64_t timestamp,
                         const std::string& payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back('\x01');
  put_le(out, subscription, 4);
  put_le(out, timestamp, 8);
  out += payload;
  return out;
}

std::string time_message(std::uint64_t timestamp) {
  std::string out(1, '\x02');
  put_le(out, timestamp, 8);
  return out;
}

std::string status(int level, const std::string& message) {
  return dump({{"op", "status"}, {"level", level}, {"message", message}});
}

bool offers_subprotocol(const http::Request& request) {
  for (const auto& [name, value] : request.headers) {
    if (name != "sec-websocket-protocol") continue;
    std::stringstream list(value);
    for (std::string item; std::getline(list, item, ',');) {
      const auto start = item.find_first_not_of(" \t");
      const auto end = item.find_last_not_of(" \t");
      if (start != std::string::npos && item.substr(start, end - start + 1) == kSubprotocol) {
        return true;
      }
    }
  }
  return false;
}

bool is_image_channel(int channel) {
  return channel == kKinectRgbChannel || channel == kKinectDepthChannel ||
         channel == kKinectCalibrationChannel;
}

// One rendered Kinect frame's messages (empty: not wanted).
struct KinectMessages {
  std::uint64_t timestamp = 0;  // ns, simulated time of the rendered state
  std::string rgb, depth, calibration;
};

// One Kinect frame to render for a client: what to render and which messages to make of it.
struct ImageJob {
  sim::SnapshotPtr snapshot;
  render::RenderRequest request;
  bool depth = false;        // /kinect/depth subscribed (the Kinect model applied)
  bool calibration = false;  // /kinect/calibration subscribed
  render::KinectModel kinect;
  std::uint64_t index = 0;  // the Kinect model's noise frame
};

// Where a client's Kinect images come from: the render thread and the Kinect model's settings.
struct ImageSource {
  render::RenderService& render;
  perception::KinectSettings& kinect;
  double rate = kDefaultImageRate;  // Hz
};

class FoxgloveClient : public LiveSubscriber, public std::enable_shared_from_this<FoxgloveClient> {
 public:
  FoxgloveClient(http::WebSocketConnectionPtr connection, double rate, ImageSource images)
      : connection_(std::move(connection)), rate_(rate), images_(images) {}

  void greet(const std::string& scene_name) {
    connection_->send(dump({{"op", "serverInfo"},
                            {"name", "porthos"},
                            {"capabilities", json::array({"time"})},
                            {"supportedEncodings", json::array()},
                            {"metadata", {{"scene", scene_name}}},
                            {"sessionId", session_id()}}));
    json channels = json::array();
    for (const auto& c : foxglove_channels()) {
      channels.push_back({{"id", c.id},
                          {"topic", c.topic},
                          {"encoding", "json"},
                          {"schemaName", c.schema_name},
                          {"schema", c.schema},
                          {"schemaEncoding", "jsonschema"}});
    }
    connection_->send(dump({{"op", "advertise"}, {"channels", channels}}));
  }

  double period() const override {
    std::lock_guard lock(mutex_);
    bool fast = false;
    bool images = false;
    for (const auto& [id, channel] : subscriptions_) {
      fast = fast || channel == kTfChannel || channel == kJointStatesChannel;
      images = images || is_image_channel(channel);
    }
    double period = subscriptions_.empty() ? 0.0 : kSlowPeriod;
    if (fast) period = 1.0 / rate_;
    if (images) period = std::min(period, 1.0 / images_.rate);
    return period;
  }

  void tick(LiveFrame& frame, double now) override {
    std::optional<ImageJob> images;
    {
      std::lock_guard lock(mutex_);
      send_due(frame, now);
      images = due_images(frame, now);
    }
    // Outside the lock: a stopping render service calls the failure callback at once.
    if (images) submit_images(*images);
  }

  void job_event(const JobEvent& event) override {
    std::lock_guard lock(mutex_);
    for (const auto& [id, channel] : subscriptions_) {
      if (channel != kJobsChannel) continue;
      const std::string payload =
          R"({"timestamp":{"sec":)" + std::to_string(event.timestamp_ns / 1000000000) +
          R"(,"nsec":)" + std::to_string(event.timestamp_ns % 1000000000) + R"(},"event":")" +
          event.event + R"(","job":)" + event.job_summary + "}";
      connection_->send(message_data(id, event.timestamp_ns, payload), true);
    }
  }

  void on_message(std::string_view text, bool binary) override {
    if (binary) {
      connection_->send(status(2, "this server takes no client messages (no clientPublish)"));
      return;
    }
    try {
      const auto message = api::parse_object(text);
      const auto op = message.value("op", std::string());
      if (op == "subscribe") return subscribe(message);
      if (op == "unsubscribe") return unsubscribe(message);
      connection_->send(
          status(1, "unsupported op '" + op + "' (this server: subscribe, unsubscribe)"));
    } catch (const std::exception& error) {
      connection_->send(status(2, std::string("bad message: ") + error.what()));
    }
  }

 private:
  static constexpr int kTimeSlot = -2;  // unused by subscriptions (ids are uint32)

  static std::string session_id() {
    return std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                              std::chrono::system_clock::now().time_since_epoch())
                              .count());
  }

  // The due messages of the state-type channels (mutex_ held).
  void send_due(LiveFrame& frame, double now) {
    const auto& snapshot = frame.snapshot();
    const bool fresh_step = snapshot.step != last_step_;
    const bool fast_due = fresh_step && now >= next_fast_;
    if (fast_due) {
      const double period = 1.0 / rate_;
      next_fast_ = std::max(next_fast_ + period, now - period);
      last_step_ = snapshot.step;
    }
    const bool scene_due = now >= next_scene_;
    if (scene_due) next_scene_ = now + kScenePeriod;
    const bool octomap_due = now >= next_octomap_;
    const std::uint64_t t = frame.timestamp_ns();
    bool sent = false;
    for (const auto& [id, channel] : subscriptions_) {
      const std::string* payload = nullptr;
      if (channel == kTfChannel && fast_due) payload = &frame.transforms();
      if (channel == kJointStatesChannel && fast_due) payload = &frame.joint_states();
      if (channel == kSceneChannel && scene_due) payload = &frame.scene();
      if (channel == kOctomapChannel && octomap_due) {
        const auto map = frame.octomap_version();
        if (map != octomap_version_) {
          octomap_version_ = map;
          next_octomap_ = now + kOctomapPeriod;
          payload = &frame.octomap();
        }
      }
      if (payload == nullptr) continue;
      connection_->send(message_data(id, t, *payload), true, static_cast<int>(id));
      sent = true;
    }
    if (sent) connection_->send(time_message(t), true, kTimeSlot);
  }

  // The Kinect frame to render now, if one is due (mutex_ held; marks it in flight).
  std::optional<ImageJob> due_images(const LiveFrame& frame, double now) {
    if (!images_wanted() || image_in_flight_ || now < next_image_) return std::nullopt;
    const double period = 1.0 / images_.rate;
    // On schedule, or (first frame, a slow render) a new schedule from now.
    next_image_ = next_image_ + period < now ? now + period : next_image_ + period;
    const int camera = frame.snapshot().scene->robot.kinect_camera();
    if (camera < 0) return std::nullopt;
    ImageJob job;
    job.snapshot = frame.snapshot_ptr();
    job.request.view.camera_id = camera;
    job.request.rgb = subscribed(kKinectRgbChannel);
    job.depth = subscribed(kKinectDepthChannel);
    job.request.depth = job.depth || !job.request.rgb;  // calibration alone renders something
    job.calibration = subscribed(kKinectCalibrationChannel);
    job.kinect = images_.kinect.get();
    job.index = job.kinect.enabled && job.depth ? images_.kinect.next_frame() : 0;
    image_in_flight_ = true;
    return job;
  }

  bool subscribed(int channel) const {
    for (const auto& [id, c] : subscriptions_) {
      if (c == channel) return true;
    }
    return false;
  }

  bool images_wanted() const {
    return subscribed(kKinectRgbChannel) || subscribed(kKinectDepthChannel) ||
           subscribed(kKinectCalibrationChannel);
  }

  void submit_images(const ImageJob& job) {
    std::weak_ptr<FoxgloveClient> self = weak_from_this();
    const bool queued = images_.render.submit(
        [self, job](render::Renderer& renderer) {
          auto frame = renderer.render(*job.snapshot, job.request);
          KinectMessages messages;
          messages.timestamp = static_cast<std::uint64_t>(std::llround(frame.sim_time * 1e9));
          if (job.request.rgb) messages.rgb = rgb_image_json(frame);
          if (job.depth && job.kinect.enabled) job.kinect.apply(frame.depth, job.index);
          if (job.depth) messages.depth = depth_image_json(frame);
          if (job.calibration) messages.calibration = camera_calibration_json(frame);
          if (auto client = self.lock()) client->deliver(messages);
        },
        [self](const std::string& error) {
          if (auto client = self.lock()) client->image_failed(error);
        });
    if (!queued) {
      std::lock_guard lock(mutex_);
      image_in_flight_ = false;
    }
  }

  // On the render thread: the frame's messages to whoever still subscribes to them.
  void deliver(const KinectMessages& messages) {
    std::lock_guard lock(mutex_);
    image_in_flight_ = false;
    bool sent = false;
    for (const auto& [id, channel] : subscriptions_) {
      const std::string* payload = nullptr;
      if (channel == kKinectRgbChannel) payload = &messages.rgb;
      if (channel == kKinectDepthChannel) payload = &messages.depth;
      if (channel == kKinectCalibrationChannel) payload = &messages.calibration;
      if (payload == nullptr || payload->empty()) continue;
      connection_->send(message_data(id, messages.timestamp, *payload), true, static_cast<int>(id));
      sent = true;
    }
    if (sent) connection_->send(time_message(messages.timestamp), true, kTimeSlot);
  }

  void image_failed(const std::string& error) {
    std::lock_guard lock(mutex_);
    image_in_flight_ = false;
    if (!image_failure_told_) connection_->send(status(2, "Kinect rendering failed: " + error));
    image_failure_told_ = true;
  }

  void subscribe(const json& message) {
    const auto& list = message.at("subscriptions");
    std::lock_guard lock(mutex_);
    for (const auto& item : list) {
      const auto id = item.at("id").get<std::uint32_t>();
      const auto channel = item.at("channelId").get<int>();
      bool known = false;
      for (const auto& c : foxglove_channels()) known = known || c.id == channel;
      if (!known) {
        connection_->send(status(2, "no channel " + std::to_string(channel)));
      } else if (subscriptions_.contains(id)) {
        connection_->send(status(2, "subscription id " + std::to_string(id) + " is in use"));
      } else {
        subscriptions_[id] = channel;
        if (channel == kSceneChannel) next_scene_ = 0.0;  // at once
        if (channel == kOctomapChannel) octomap_version_ = ~std::uint64_t{0};
        if (channel == kTfChannel || channel == kJointStatesChannel) {
          last_step_ = ~std::uint64_t{0};
          next_fast_ = 0.0;
        }
      }
    }
  }

  void unsubscribe(const json& message) {
    std::lock_guard lock(mutex_);
    for (const auto& id : message.at("subscriptionIds")) {
      subscriptions_.erase(id.get<std::uint32_t>());
    }
  }

  http::WebSocketConnectionPtr connection_;
  const double rate_;
  mutable std::mutex mutex_;
  std::map<std::uint32_t, int> subscriptions_;  // subscription id -> channel id
  double next_fast_ = 0.0;
  double next_scene_ = 0.0;
  double next_octomap_ = 0.0;
  std::uint64_t last_step_ = ~std::uint64_t{0};
  std::uint64_t octomap_version_ = ~std::uint64_t{0};
  const ImageSource images_;
  double next_image_ = 0.0;
  bool image_in_flight_ = false;  // a frame queued or rendering: at most one per client
  bool image_failure_told_ = false;
};

}  // namespace

void add_foxglove_routes(http::Router& router, Context& context) {
  router.add_websocket("/v1/foxglove", [&context](const http::Request& request) {
    if (!offers_subprotocol(request)) {
      throw Error(ErrorCode::bad_request, std::string("the Foxglove route speaks subprotocol ") +
                                              kSubprotocol + " only (Sec-WebSocket-Protocol)");
    }
    api::QueryReader query(request.query);
    const double rate = LiveHub::checked_rate(query.number("rate").value_or(kDefaultRate));
    const double image_rate = query.number("image_rate").value_or(kDefaultImageRate);
    if (!(image_rate > 0.0 && image_rate <= kMaxImageRate)) {
      throw Error(ErrorCode::out_of_range, "image_rate must be in (0, 30] Hz");
    }
    query.string("token");  // checked by the server
    query.finish();
    http::WebSocketAccept accept;
    accept.subprotocol = kSubprotocol;
    accept.open = [&context, rate, image_rate](const http::WebSocketConnectionPtr& connection) {
      auto client = std::make_shared<FoxgloveClient>(
          connection, rate, ImageSource{context.render, context.kinect, image_rate});
      client->greet(context.sim.latest()->scene->name);
      return context.live->connect(client);
    };
    return accept;
  });
}

}  // namespace porthos::routes
