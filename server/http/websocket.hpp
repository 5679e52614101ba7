#pragma once
// WebSocket routes: the HTTP server upgrades a request whose path is a WebSocket route (after
// the same Host, Origin and token checks as any route; the token may also come as ?token=, which
// is all a browser's WebSocket can send) and hands the route a WebSocketConnection.
//
// Back-pressure: messages are queued per connection and written one at a time. A message sent
// with a slot replaces an unsent message in the same slot, so a slow reader of a latest-value
// topic (state, transforms) gets the newest value, never a backlog; other messages (events) are
// kept, up to a byte budget, past which the connection is closed as too slow. A write that does
// not complete within the write timeout (a client that stopped reading) closes it too.

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "http/message.hpp"

namespace porthos::http {

// One upgraded connection. Every member may be called from any thread.
class WebSocketConnection {
 public:
  static constexpr int kNoSlot = -1;
  virtual ~WebSocketConnection() = default;
  // Queues a text (or binary) message; `slot` >= 0 replaces an unsent message in that slot.
  virtual void send(std::string payload, bool binary = false, int slot = kNoSlot) = 0;
  // Closes with a close frame saying why (normal closure).
  virtual void close(std::string reason = {}) = 0;
  virtual const std::string& remote() const = 0;
};
using WebSocketConnectionPtr = std::shared_ptr<WebSocketConnection>;

// What a route does with a connection once open. Called on the connection's strand, one at a
// time; `on_close` once, when it is gone (after which sends are ignored).
struct WebSocketHandlers {
  std::function<void(std::string_view message, bool binary)> on_message;
  std::function<void()> on_close;
};

// A route's answer to an upgrade request: the subprotocol to select (empty: none) and what to do
// once the handshake is done.
struct WebSocketAccept {
  std::string subprotocol;
  std::function<WebSocketHandlers(const WebSocketConnectionPtr&)> open;
};

// Decides on an upgrade request (its query, its Sec-WebSocket-Protocol header); throws
// porthos::Error to refuse it with that HTTP error instead.
using WebSocketRoute = std::function<WebSocketAccept(const Request& request)>;

struct WebSocketLimits {
  std::size_t max_queued_bytes = std::size_t{16} << 20;  // unsent messages per connection
  std::size_t max_message_in = 64 * 1024;                // bytes a client may send at once
  std::chrono::milliseconds write_timeout{10000};        // one message to a client
  std::chrono::milliseconds handshake_timeout{10000};
};

}  // namespace porthos::http
