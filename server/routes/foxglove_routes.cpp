// GET /v1/foxglove: the server side of the Foxglove WebSocket protocol (subprotocol
// foxglove.websocket.v1, JSON message encoding with JSON Schemas), so Foxglove and Lichtblick can
// open the live robot. On connection: serverInfo (capability "time": message times are simulated
// time), then one advertise of every channel (foxglove_messages.hpp). Clients subscribe and
// unsubscribe; each subscribed channel's messages go out as binary Message Data frames with the
// subscription id and the simulated time. /tf and /joint_states follow the `rate` (Hz, default 50),
// /scene is sent on subscription and every second, /octomap whenever the map changes (at most
// twice a second), /jobs as jobs change.

#include <chrono>
#include <map>
#include <mutex>
#include <sstream>

#include "porthos/api/json_input.hpp"
#include "porthos/api/query_input.hpp"
#include "routes/foxglove_messages.hpp"
#include "routes/live_hub.hpp"
#include "routes/routes.hpp"

namespace porthos::routes {

namespace {

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr double kDefaultRate = 50.0;
constexpr double kScenePeriod = 1.0;    // s
constexpr double kOctomapPeriod = 0.5;  // s, at most
constexpr double kSlowPeriod = 0.1;     // s: ticks when only slow channels are subscribed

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

class FoxgloveClient : public LiveSubscriber {
 public:
  FoxgloveClient(http::WebSocketConnectionPtr connection, double rate)
      : connection_(std::move(connection)), rate_(rate) {}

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
    for (const auto& [id, channel] : subscriptions_) {
      fast = fast || channel == kTfChannel || channel == kJointStatesChannel;
    }
    if (fast) return 1.0 / rate_;
    return subscriptions_.empty() ? 0.0 : kSlowPeriod;
  }

  void tick(LiveFrame& frame, double now) override {
    std::lock_guard lock(mutex_);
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
    query.string("token");  // checked by the server
    query.finish();
    http::WebSocketAccept accept;
    accept.subprotocol = kSubprotocol;
    accept.open = [&context, rate](const http::WebSocketConnectionPtr& connection) {
      auto client = std::make_shared<FoxgloveClient>(connection, rate);
      client->greet(context.sim.latest()->scene->name);
      return context.live->connect(client);
    };
    return accept;
  });
}

}  // namespace porthos::routes
