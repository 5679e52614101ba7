// GET /v1/stream: a WebSocket of JSON text messages {"topic": ..., "data": ...}. The query picks
// the topics (state, jobs) and the state rate; a message {"topics": [...], "rate": N} changes
// them. State is latest-value (a slow reader gets the newest, never a backlog); job events are
// all delivered, each job's progress coalesced to its latest.

#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "porthos/api/json_input.hpp"
#include "porthos/api/query_input.hpp"
#include "routes/live_hub.hpp"
#include "routes/routes.hpp"

namespace porthos::routes {

namespace {

constexpr double kDefaultRate = 50.0;  // Hz
constexpr int kStateSlot = 0;

struct StreamSettings {
  bool state = true;
  bool jobs = true;
  double rate = kDefaultRate;
};

std::set<std::string> parse_topics(const std::vector<std::string>& names) {
  std::set<std::string> topics;
  for (const auto& name : names) {
    if (name != "state" && name != "jobs") {
      throw Error(ErrorCode::invalid_value,
                  "unknown stream topic '" + name + "' (topics: state, jobs)");
    }
    topics.insert(name);
  }
  return topics;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> names;
  std::stringstream list(text);
  for (std::string name; std::getline(list, name, ',');) names.push_back(name);
  return names;
}

StreamSettings settings_from_query(const http::Request& request) {
  api::QueryReader query(request.query);
  StreamSettings settings;
  if (const auto topics = query.string("topics")) {
    const auto chosen = parse_topics(split_list(*topics));
    settings.state = chosen.contains("state");
    settings.jobs = chosen.contains("jobs");
  }
  if (const auto rate = query.number("rate")) settings.rate = LiveHub::checked_rate(*rate);
  query.string("token");  // checked by the server
  query.finish();
  return settings;
}

std::vector<std::string> topic_names(const api::Json& array) {
  std::vector<std::string> names;
  for (const auto& item : array) {
    if (!item.is_string()) throw Error(ErrorCode::invalid_type, "topics must be strings");
    names.push_back(item.get<std::string>());
  }
  return names;
}

// A job's progress events share a slot: only the latest unsent one is kept.
int progress_slot(const std::string& job) {
  return 1 + static_cast<int>(std::hash<std::string>{}(job) % 1000000000);
}

class StreamClient : public LiveSubscriber {
 public:
  StreamClient(http::WebSocketConnectionPtr connection, StreamSettings settings)
      : connection_(std::move(connection)), settings_(settings) {}

  double period() const override {
    std::lock_guard lock(mutex_);
    return settings_.state ? 1.0 / settings_.rate : 0.0;
  }

  void tick(LiveFrame& frame, double now) override {
    std::lock_guard lock(mutex_);
    if (!settings_.state || now < next_due_) return;
    if (frame.snapshot().step == last_step_) return;  // nothing new (paused)
    const double period = 1.0 / settings_.rate;
    next_due_ = std::max(next_due_ + period, now - period);
    last_step_ = frame.snapshot().step;
    connection_->send(frame.state_message(), false, kStateSlot);
  }

  void job_event(const JobEvent& event) override {
    {
      std::lock_guard lock(mutex_);
      if (!settings_.jobs) return;
    }
    connection_->send(
        R"({"topic":"jobs","data":)" + event.data + "}", false,
        event.event == "progress" ? progress_slot(event.job) : http::WebSocketConnection::kNoSlot);
  }

  // {"topics": [...], "rate": N}: either, or both.
  void on_message(std::string_view text, bool binary) override {
    try {
      if (binary) throw Error(ErrorCode::bad_request, "the stream takes JSON text messages");
      const auto body = api::parse_object(text);
      api::ObjectReader reader(body);
      const auto* topics = reader.optional_array("topics");
      const auto rate = reader.optional_number("rate");
      reader.finish();
      // All checked before anything changes.
      const auto chosen =
          topics != nullptr ? std::optional(parse_topics(topic_names(*topics))) : std::nullopt;
      const auto new_rate = rate ? std::optional(LiveHub::checked_rate(*rate)) : std::nullopt;
      std::lock_guard lock(mutex_);
      if (chosen) {
        settings_.state = chosen->contains("state");
        settings_.jobs = chosen->contains("jobs");
        last_step_ = ~std::uint64_t{0};  // a fresh state at once
      }
      if (new_rate) settings_.rate = *new_rate;
      next_due_ = 0.0;
    } catch (const Error& error) {
      const nlohmann::json message = {
          {"topic", "error"},
          {"data", {{"error", std::string(to_string(error.code()))}, {"message", error.what()}}}};
      connection_->send(message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    }
  }

 private:
  http::WebSocketConnectionPtr connection_;
  mutable std::mutex mutex_;
  StreamSettings settings_;
  double next_due_ = 0.0;
  std::uint64_t last_step_ = ~std::uint64_t{0};
};

}  // namespace

void add_stream_routes(http::Router& router, Context& context) {
  router.add_websocket("/v1/stream", [&context](const http::Request& request) {
    const auto settings = settings_from_query(request);
    http::WebSocketAccept accept;
    accept.open = [&context, settings](const http::WebSocketConnectionPtr& connection) {
      return context.live->connect(std::make_shared<StreamClient>(connection, settings));
    };
    return accept;
  });
}

}  // namespace porthos::routes
