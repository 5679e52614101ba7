#include "http/websocket_session.hpp"

#include <cstdint>
#include <deque>

#include <spdlog/spdlog.h>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

namespace porthos::http {

namespace beast = boost::beast;
namespace bhttp = boost::beast::http;
namespace websocket = boost::beast::websocket;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

constexpr auto kIdleTimeout = std::chrono::seconds(30);  // pinged at half of it
// A connection asked to close is dropped after this if it has not ended (a write under way to a
// client that stopped reading, a close frame unanswered): the server's shutdown waits for its
// connections only 2 s, and a connection ended by the I/O context's destruction instead would
// keep its handlers, which hold it (a cycle that finish() is there to break).
constexpr auto kCloseTimeout = std::chrono::seconds(1);

class WebSocketSession : public WebSocketConnection,
                         public std::enable_shared_from_this<WebSocketSession> {
 public:
  WebSocketSession(tcp::socket socket, bhttp::request<bhttp::string_body> request,
                   std::shared_ptr<void> keep_alive, std::string remote,
                   const WebSocketLimits& limits, WebSocketAccept accept)
      : ws_(std::move(socket)),
        write_timer_(ws_.get_executor()),
        close_timer_(ws_.get_executor()),
        request_(std::move(request)),
        keep_alive_(std::move(keep_alive)),
        remote_(std::move(remote)),
        limits_(limits),
        accept_(std::move(accept)) {}

  void start() {
    asio::post(ws_.get_executor(), [self = shared_from_this()] { self->handshake(); });
  }

  void send(std::string payload, bool binary, int slot) override {
    asio::post(ws_.get_executor(),
               [self = shared_from_this(), payload = std::move(payload), binary, slot]() mutable {
                 self->enqueue(std::move(payload), binary, slot);
               });
  }

  void close(std::string reason) override {
    asio::post(ws_.get_executor(), [self = shared_from_this(), reason = std::move(reason)] {
      if (self->finished_ || self->close_requested_) return;
      if (!self->open_) return self->drop();  // mid-handshake: nothing to close politely
      self->close_requested_ = true;
      self->close_reason_ = reason;
      // Whether a write is still under way or the close frame goes unanswered, the connection
      // ends within kCloseTimeout.
      self->close_timer_.expires_after(kCloseTimeout);
      self->close_timer_.async_wait([weak = self->weak_from_this()](beast::error_code ec) {
        if (ec) return;
        if (auto session = weak.lock()) session->drop();
      });
      if (!self->writing_) self->close_now();
    });
  }

  const std::string& remote() const override { return remote_; }

 private:
  struct Outgoing {
    std::string payload;
    bool binary = false;
    int slot = kNoSlot;
  };

  void handshake() {
    ws_.set_option(websocket::stream_base::timeout{limits_.handshake_timeout, kIdleTimeout, true});
    ws_.set_option(websocket::stream_base::decorator(
        [protocol = accept_.subprotocol](websocket::response_type& response) {
          response.set(bhttp::field::server, "porthos");
          if (!protocol.empty()) response.set(bhttp::field::sec_websocket_protocol, protocol);
        }));
    ws_.read_message_max(limits_.max_message_in);
    ws_.async_accept(request_, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return self->finish();
      self->open_ = true;
      try {
        if (self->accept_.open) self->handlers_ = self->accept_.open(self);
      } catch (const std::exception& error) {
        spdlog::error("WebSocket {} failed to open: {}", std::string(self->request_.target()),
                      error.what());
        return self->drop();
      }
      self->read();
    });
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->finish();
      const auto data = self->buffer_.cdata();
      const std::string_view message(static_cast<const char*>(data.data()), data.size());
      try {
        if (self->handlers_.on_message) self->handlers_.on_message(message, !self->ws_.got_text());
      } catch (const std::exception& error) {
        spdlog::warn("WebSocket {} message handler failed: {}",
                     std::string(self->request_.target()), error.what());
      }
      self->buffer_.consume(self->buffer_.size());
      self->read();
    });
  }

  void enqueue(std::string payload, bool binary, int slot) {
    if (finished_ || close_requested_ || !open_) return;
    if (slot != kNoSlot) {
      // The message being written (the front, while writing) cannot be replaced.
      for (std::size_t k = writing_ ? 1 : 0; k < queue_.size(); ++k) {
        auto& queued = queue_[k];
        if (queued.slot != slot) continue;
        queued_bytes_ += payload.size();
        queued_bytes_ -= queued.payload.size();
        queued.payload = std::move(payload);
        queued.binary = binary;
        return;
      }
    }
    queued_bytes_ += payload.size();
    queue_.push_back({std::move(payload), binary, slot});
    if (queued_bytes_ > limits_.max_queued_bytes) {
      spdlog::warn("WebSocket client {} reads too slowly ({} bytes unsent): dropped", remote_,
                   queued_bytes_);
      return drop();
    }
    if (!writing_) write_next();
  }

  void write_next() {
    writing_ = true;
    const std::uint64_t write = ++writes_started_;
    const auto& message = queue_.front();
    ws_.binary(message.binary);
    write_timer_.expires_after(limits_.write_timeout);
    write_timer_.async_wait([weak = weak_from_this(), write](beast::error_code ec) {
      if (ec) return;
      // An expiry already queued when its write completed (cancel() cannot recall it) is stale.
      if (auto self = weak.lock(); self && self->writing_ && self->writes_started_ == write) {
        spdlog::warn("WebSocket client {} stopped reading: dropped", self->remote_);
        self->drop();
      }
    });
    ws_.async_write(asio::buffer(message.payload),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) {
                      self->write_timer_.cancel();
                      self->writing_ = false;
                      if (!self->queue_.empty()) {
                        self->queued_bytes_ -= self->queue_.front().payload.size();
                        self->queue_.pop_front();
                      }
                      if (ec) return self->finish();
                      if (!self->queue_.empty() && !self->close_requested_) {
                        return self->write_next();
                      }
                      if (self->close_requested_) self->close_now();
                    });
  }

  void close_now() {
    ws_.async_close(websocket::close_reason(websocket::close_code::normal, close_reason_),
                    [self = shared_from_this()](beast::error_code) { self->drop(); });
  }

  // Ends the connection at once: pending operations complete with errors.
  void drop() {
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().close(ignored);
    finish();
  }

  void finish() {
    if (finished_) return;
    finished_ = true;
    write_timer_.cancel();
    close_timer_.cancel();
    queue_.clear();
    queued_bytes_ = 0;
    if (open_ && handlers_.on_close) {
      try {
        handlers_.on_close();
      } catch (const std::exception& error) {
        spdlog::warn("WebSocket close handler failed: {}", error.what());
      }
    }
    handlers_ = {};  // they may hold the connection: break the cycle
  }

  websocket::stream<beast::tcp_stream> ws_;
  asio::steady_timer write_timer_;
  asio::steady_timer close_timer_;  // from close(): the connection ends by then
  bhttp::request<bhttp::string_body> request_;
  std::shared_ptr<void> keep_alive_;
  std::string remote_;
  WebSocketLimits limits_;
  WebSocketAccept accept_;
  WebSocketHandlers handlers_;
  beast::flat_buffer buffer_;
  std::deque<Outgoing> queue_;
  std::size_t queued_bytes_ = 0;
  bool open_ = false;
  bool writing_ = false;
  std::uint64_t writes_started_ = 0;  // numbers each write, so its timer knows if it is stale
  bool close_requested_ = false;
  bool finished_ = false;
  std::string close_reason_;
};

}  // namespace

WebSocketConnectionPtr start_websocket(tcp::socket socket,
                                       bhttp::request<bhttp::string_body> request,
                                       std::shared_ptr<void> keep_alive, std::string remote,
                                       const WebSocketLimits& limits, WebSocketAccept accept) {
  auto session = std::make_shared<WebSocketSession>(std::move(socket), std::move(request),
                                                    std::move(keep_alive), std::move(remote),
                                                    limits, std::move(accept));
  session->start();
  return session;
}

}  // namespace porthos::http
