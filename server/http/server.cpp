#include "http/server.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>

#include <spdlog/spdlog.h>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

#include "http/framing.hpp"
#include "http/response_head.hpp"
#include "http/websocket_session.hpp"

namespace porthos::http {

namespace beast = boost::beast;
namespace bhttp = boost::beast::http;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

constexpr std::size_t kHeaderLimit = 16 * 1024;
constexpr std::size_t kLargeResponse = 64 * 1024;  // smaller answers always go out
constexpr auto kDrainTime = std::chrono::seconds(2);
constexpr std::size_t kDrainBytes = 1 << 20;
constexpr auto kAcceptBackoff = std::chrono::milliseconds(100);

std::string_view to_std(beast::string_view view) { return {view.data(), view.size()}; }

Method to_method(bhttp::verb verb) {
  switch (verb) {
    case bhttp::verb::get:
      return Method::get;
    case bhttp::verb::post:
      return Method::post;
    case bhttp::verb::put:
      return Method::put;
    case bhttp::verb::delete_:
      return Method::del;
    case bhttp::verb::options:
      return Method::options;
    default:
      return Method::other;
  }
}

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// "application/json; charset=utf-8" -> "application/json".
std::string media_type(std::string_view value) {
  std::string out = lower(value.substr(0, value.find(';')));
  while (!out.empty() && (out.back() == ' ' || out.back() == '\t')) out.pop_back();
  while (!out.empty() && (out.front() == ' ' || out.front() == '\t')) out.erase(out.begin());
  return out;
}

}  // namespace

// What the listener and its sessions share.
struct Shared {
  Shared(const Router& r, ServerOptions o) : router(r), options(std::move(o)) {}
  const Router& router;
  ServerOptions options;
  std::atomic<bool> stopping{false};
  std::atomic<std::size_t> in_flight{0};  // response bytes being written
  std::atomic<std::size_t> sessions{0};
  std::atomic<std::size_t> refused{0};
  std::atomic<std::size_t> accept_errors{0};
  std::atomic<std::size_t> overloaded{0};
  std::mutex clients_mutex;
  std::map<std::string, std::size_t> per_client;  // open connections by remote address
  std::mutex websockets_mutex;
  std::vector<std::weak_ptr<WebSocketConnection>> websockets;  // upgraded, closed at shutdown
};

// One admitted connection in the counts, overall and per client, while it lives (it moves from
// the HTTP session to the WebSocket one on an upgrade).
struct ConnectionSlot {
  ConnectionSlot(std::shared_ptr<Shared> s, std::string r)
      : shared(std::move(s)), remote(std::move(r)) {}
  ConnectionSlot(const ConnectionSlot&) = delete;
  ConnectionSlot& operator=(const ConnectionSlot&) = delete;
  ~ConnectionSlot() {
    --shared->sessions;
    std::lock_guard lock(shared->clients_mutex);
    if (--shared->per_client[remote] == 0) shared->per_client.erase(remote);
  }
  std::shared_ptr<Shared> shared;
  std::string remote;
};

class Session : public std::enable_shared_from_this<Session> {
  using Clock = std::chrono::steady_clock;

 public:
  Session(tcp::socket socket, std::shared_ptr<Shared> shared, std::string remote)
      : socket_(std::move(socket)),
        timer_(socket_.get_executor()),
        shared_(std::move(shared)),
        remote_(std::move(remote)),
        slot_(std::make_shared<ConnectionSlot>(shared_, remote_)) {}

  void start() {
    // Writes are tried at once (write_answer): a full socket says would_block instead of blocking
    // the I/O thread. Asynchronous operations are unaffected.
    beast::error_code failed;
    socket_.non_blocking(true, failed);
    write_at_once_ = !failed;  // else a write at once could block the strand: all asynchronous
    asio::dispatch(socket_.get_executor(), [self = shared_from_this()] { self->read_request(); });
  }

  // Closes the connection if it waits for a request (server shutdown).
  void close_if_idle() {
    asio::post(socket_.get_executor(), [self = shared_from_this()] {
      if (self->idle_) self->close();
    });
  }

  // The answer to the current request; from any thread. Inline when called on the session's
  // strand (a route that answers at once): a post would queue it and, on two I/O threads, often
  // wake the other thread for it.
  void answer(Response response) {
    asio::dispatch(socket_.get_executor(),
                   [self = shared_from_this(), response = std::move(response)]() mutable {
                     self->send(std::move(response));
                   });
  }

 private:
  // Waits for a whole header block in the buffer, then checks it before Beast parses it.
  void read_request() {
    idle_ = true;
    expires_after(shared_->options.idle_timeout);
    scan_header();
  }

  void scan_header() {
    const auto data = static_cast<const char*>(buffer_.data().data());
    const std::string_view buffered(data, buffer_.size());
    if (const auto end = buffered.find("\r\n\r\n"); end != std::string_view::npos) {
      return on_header_block(buffered.substr(0, end + 4));
    }
    if (buffer_.size() > kHeaderLimit) {
      return refuse(Error(ErrorCode::headers_too_large, "request headers exceed 16 KiB"));
    }
    socket_.async_read_some(
        buffer_.prepare(4096), [self = shared_from_this()](beast::error_code ec, std::size_t n) {
          if (ec) return self->close();
          self->buffer_.commit(n);
          if (self->idle_) {  // the first bytes of a request: from now on it must arrive in time
            self->idle_ = false;
            self->expires_after(self->shared_->options.request_timeout);
          }
          self->scan_header();
        });
  }

  void on_header_block(std::string_view block) {
    idle_ = false;
    if (block.size() > kHeaderLimit) {  // the whole block may arrive at once, over the limit
      return refuse(Error(ErrorCode::headers_too_large, "request headers exceed 16 KiB"));
    }
    if (auto error = check_framing(block)) return refuse(*error);
    parser_.emplace();
    parser_->header_limit(kHeaderLimit);
    // No limit while the header is parsed (Beast would check Content-Length against it before
    // the route is known); the route's limit is set as soon as it is.
    parser_->body_limit(std::numeric_limits<std::uint64_t>::max());  // not boost::none: Beast 1.74
    // compares lengths with the optional itself, and any length is greater than none.
    beast::error_code ec;
    while (!parser_->is_header_done() && !ec && buffer_.size() > 0) {
      buffer_.consume(parser_->put(buffer_.data(), ec));
    }
    if (ec || !parser_->is_header_done()) {
      return refuse(Error(ErrorCode::malformed_http,
                          "malformed HTTP request: " + (ec ? ec.message() : "incomplete header")));
    }
    on_header();
  }

  void on_header() {
    const auto& header = parser_->get();
    request_ = Request{};
    request_.method = to_method(header.method());
    request_.target = std::string(to_std(header.target()));
    request_.remote_address = remote_;
    for (const auto& field : header) {
      request_.headers.emplace_back(lower(to_std(field.name_string())),
                                    std::string(to_std(field.value())));
    }
    request_.content_type = media_type(to_std(header[bhttp::field::content_type]));
    keep_alive_ = header.keep_alive() && !shared_->stopping.load();
    version_ = header.version();
    try {
      parse_target(request_.target, request_);
    } catch (const Error& error) {
      return refuse(error);
    }
    const RouteOptions* route = shared_->router.options(request_.method, request_.segments);
    if (auto error = check_access(shared_->options.access, request_, route && route->public_route,
                                  route && route->query_token)) {
      return refuse(*error);
    }
    if (beast::websocket::is_upgrade(header)) {
      if (const auto* websocket = shared_->router.websocket(request_.segments)) {
        return upgrade(*websocket);
      }
    }
    const std::size_t limit = route ? route->body_limit : RouteOptions::kDefaultBodyLimit;
    parser_->body_limit(limit);
    if (const auto length = parser_->content_length(); length && *length > limit) {
      return refuse(Error(
          ErrorCode::payload_too_large,
          "request body exceeds the limit for this route (" + std::to_string(limit) + " bytes)"));
    }
    if (beast::iequals(header[bhttp::field::expect], "100-continue")) {
      // curl waits for this before sending bodies over 1 KiB.
      auto continue_response =
          std::make_shared<bhttp::response<bhttp::empty_body>>(bhttp::status::continue_, 11);
      bhttp::async_write(
          socket_, *continue_response,
          [self = shared_from_this(), continue_response](beast::error_code ec, std::size_t) {
            if (ec) return self->close();
            self->read_body();
          });
      return;
    }
    read_body();
  }

  // Hands the connection to the WebSocket route, which may refuse it with an HTTP error.
  void upgrade(const WebSocketRoute& route) {
    WebSocketAccept accept;
    try {
      accept = route(request_);
    } catch (const Error& error) {
      return refuse(error);
    } catch (const std::exception& error) {
      spdlog::error("WebSocket {} refused: {}", request_.path, error.what());
      return refuse(Error(ErrorCode::internal, error.what()));
    }
    stop_timer();  // the WebSocket session keeps its own time
    beast::error_code ignored;
    socket_.non_blocking(false, ignored);  // as Beast's WebSocket stream expects it
    auto connection = start_websocket(std::move(socket_), parser_->release(), std::move(slot_),
                                      remote_, shared_->options.websocket, std::move(accept));
    parser_.reset();
    std::lock_guard lock(shared_->websockets_mutex);
    std::erase_if(shared_->websockets, [](const auto& weak) { return weak.expired(); });
    shared_->websockets.push_back(connection);
    // Upgraded after stop() closed the others (its request was under way then): closed too.
    if (shared_->stopping.load()) connection->close("the server is stopping");
  }

  void read_body() {
    if (parser_->is_done())
      return on_body({});  // no body (a GET): no read, and no queued completion
    bhttp::async_read(
        socket_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_body(ec); });
  }

  void on_body(beast::error_code ec) {
    if (ec == bhttp::error::body_limit) {
      return refuse(
          Error(ErrorCode::payload_too_large, "request body exceeds the limit for this route"));
    }
    if (ec) return close();
    request_.body = std::move(parser_->get().body());
    parser_.reset();
    dispatch();
  }

  // Hands the request to the router with a responder that answers exactly once: a responder
  // dropped without an answer answers 500 itself.
  void dispatch() {
    struct Answer {
      std::shared_ptr<Session> session;
      std::atomic<bool> done{false};
      ~Answer() {
        if (!done.exchange(true)) {
          session->answer(Response::error(
              Error(ErrorCode::internal, "the request was dropped without an answer")));
        }
      }
    };
    expires_at(Clock::time_point::max());  // a route takes as long as it takes (a plan's wait)
    auto answer = std::make_shared<Answer>();
    answer->session = shared_from_this();
    const Responder respond = [answer](Response response) {
      if (answer->done.exchange(true)) return;
      answer->session->answer(std::move(response));
    };
    shared_->router.dispatch(std::move(request_), respond);
  }

  // Never throws: it runs inline from handlers and from the Answer guard's destructor. An answer
  // that cannot be written (Beast refuses it, memory) closes the connection instead.
  void send(Response response) noexcept {
    try {
      write_answer(std::move(response));
    } catch (const std::exception& error) {
      spdlog::error("an answer could not be written: {}", error.what());
      close();
    }
  }

  // The head and the body go out in one gather write, tried at once: on loopback and fast links
  // the socket takes a whole answer, with no asynchronous operation, no queued completion and no
  // wake-up of the other I/O thread for it. What the socket does not take is written
  // asynchronously, under the request timeout and the response budget.
  void write_answer(Response response) {
    const std::size_t size = response.payload().size();
    if (size > kLargeResponse &&
        shared_->in_flight.load() + size > shared_->options.response_budget) {
      ++shared_->overloaded;
      response = Response::error(
          Error(ErrorCode::overloaded, "the server is sending too much to slow clients; retry"));
    }
    answer_ = std::move(response);
    const bool keep_alive = keep_alive_ && !shared_->stopping.load();
    try {
      write_response_head(head_, answer_, answer_.payload().size(), version_, keep_alive);
    } catch (const std::invalid_argument& error) {  // nothing sent yet: a clean 500 instead
      spdlog::error("an answer could not be framed: {}", error.what());
      answer_ = Response::error(Error(ErrorCode::internal, "the answer could not be framed"));
      write_response_head(head_, answer_, answer_.payload().size(), version_, keep_alive);
    }
    const std::string_view body = answer_.payload();
    const std::array<asio::const_buffer, 2> buffers{asio::buffer(head_), asio::buffer(body)};
    const std::size_t total = head_.size() + body.size();
    if (!write_at_once_) return write_rest(0, keep_alive);
    beast::error_code ec;
    const std::size_t written = socket_.write_some(buffers, ec);
    if (ec && ec != asio::error::would_block) return close();
    if (!ec && written == total) return on_written(keep_alive);
    write_rest(ec ? 0 : written, keep_alive);
  }

  void write_rest(std::size_t written, bool keep_alive) {
    const std::string_view body = answer_.payload();
    std::array<asio::const_buffer, 2> rest{asio::buffer(head_), asio::buffer(body)};
    if (written < head_.size()) {
      rest[0] += written;
    } else {
      rest[0] = asio::const_buffer();
      rest[1] += written - head_.size();
    }
    const std::size_t counted = body.size();
    shared_->in_flight += counted;
    expires_after(shared_->options.request_timeout);
    asio::async_write(
        socket_, rest,
        [self = shared_from_this(), counted, keep_alive](beast::error_code ec, std::size_t) {
          self->shared_->in_flight -= counted;
          if (ec) return self->close();
          self->on_written(keep_alive);
        });
  }

  void on_written(bool keep_alive) {
    // Frees a large body now, not at the next answer (field by field: no allocation).
    answer_.body = std::string();
    answer_.shared_body.reset();
    answer_.headers.clear();
    if (!keep_alive) return close();
    // A request already in the buffer (pipelined) is taken from the queue, not by recursion: a
    // client pipelining thousands of requests must not deepen the stack per request.
    if (buffer_.size() > 0) {
      return asio::post(socket_.get_executor(),
                        [self = shared_from_this()] { self->read_request(); });
    }
    read_request();
  }

  // Answers an error and closes: the rest of the stream cannot be trusted to be framed.
  void refuse(const Error& error) {
    keep_alive_ = false;
    lingering_ = true;
    auto response = Response::error(error);
    if (error.code() == ErrorCode::unauthorized) {
      response.headers.emplace_back("WWW-Authenticate", "Bearer realm=\"porthos\"");
    }
    send(std::move(response));
  }

  void close() {
    beast::error_code ignored;
    socket_.shutdown(tcp::socket::shutdown_send, ignored);
    if (lingering_) {
      lingering_ = false;
      drain_deadline_ = Clock::now() + kDrainTime;
      return drain();
    }
    finish();
  }

  void finish() {
    beast::error_code ignored;
    socket_.close(ignored);
    stop_timer();
  }

  // After refusing a request, read and discard what the client still sends, for a bounded time
  // and number of bytes, so closing does not reset the connection before it has read the error.
  void drain() {
    if (drained_ > kDrainBytes || Clock::now() >= drain_deadline_) return finish();
    expires_at(drain_deadline_);
    socket_.async_read_some(asio::buffer(drain_buffer_),
                            [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                              if (ec) return self->finish();
                              self->drained_ += n;
                              self->drain();
                            });
  }

  // The connection's one deadline (reading a request, writing an answer, draining), moved by each
  // phase without a timer operation per socket operation (Beast's tcp_stream arms and cancels a
  // timer around every read and write): the timer wakes at the deadline it was set to and, if
  // the deadline has moved on since, waits again. None while a route works on the request.
  void expires_after(Clock::duration timeout) { expires_at(Clock::now() + timeout); }

  void expires_at(Clock::time_point deadline) {
    deadline_ = deadline;
    if (deadline == Clock::time_point::max()) return;     // a waiting timer will find none and stop
    if (waiting_ && timer_.expiry() <= deadline) return;  // it wakes first, and waits again
    timer_.expires_at(deadline);                          // cancels a wait that would wake too late
    waiting_ = true;
    timer_.async_wait([self = shared_from_this(), generation = ++generation_](
                          beast::error_code ec) { self->on_deadline(ec, generation); });
  }

  void on_deadline(beast::error_code ec, unsigned generation) {
    if (generation != generation_) return;  // a wait replaced by an earlier deadline
    waiting_ = false;
    if (ec || deadline_ == Clock::time_point::max()) return;
    if (Clock::now() < deadline_) return expires_at(deadline_);
    beast::error_code ignored;
    socket_.close(ignored);  // the pending read or write ends with an error, and closes
  }

  void stop_timer() {
    deadline_ = Clock::time_point::max();
    ++generation_;
    waiting_ = false;
    timer_.cancel();
  }

  tcp::socket socket_;
  asio::steady_timer timer_;
  Clock::time_point deadline_ = Clock::time_point::max();
  unsigned generation_ = 0;
  bool waiting_ = false;
  beast::flat_buffer buffer_{kHeaderLimit + 4096 + (std::size_t{1} << 20)};
  std::optional<bhttp::request_parser<bhttp::string_body>> parser_;
  std::shared_ptr<Shared> shared_;
  std::string remote_;
  std::shared_ptr<ConnectionSlot> slot_;
  Request request_;
  bool idle_ = true;
  bool keep_alive_ = true;
  bool lingering_ = false;
  Clock::time_point drain_deadline_;
  std::size_t drained_ = 0;
  std::array<char, 16384> drain_buffer_{};
  Response answer_;   // the answer being written (its body must outlive the write)
  std::string head_;  // its status line and fields, the buffer reused from answer to answer
  bool write_at_once_ = true;  // the socket is non-blocking: answers are tried at once
  unsigned version_ = 11;
};

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  Listener(asio::io_context& io, ServerOptions options, const Router& router)
      : io_(io),
        acceptor_(asio::make_strand(io)),
        backoff_(io),
        shared_(std::make_shared<Shared>(router, std::move(options))) {
    const tcp::endpoint endpoint(asio::ip::make_address(shared_->options.host),
                                 shared_->options.port);
    acceptor_.open(endpoint.protocol());
    acceptor_.set_option(asio::socket_base::reuse_address(true));
    acceptor_.bind(endpoint);
    acceptor_.listen(asio::socket_base::max_listen_connections);
    auto& access = shared_->options.access;
    if (access.hosts.empty()) {
      access.hosts = default_hosts(shared_->options.host, port(), shared_->options.extra_hosts);
    }
  }

  unsigned short port() const { return acceptor_.local_endpoint().port(); }

  void start() { accept(); }

  void stop() {
    shared_->stopping.store(true);
    asio::post(acceptor_.get_executor(), [self = shared_from_this()] {
      beast::error_code ignored;
      self->acceptor_.close(ignored);
      self->backoff_.cancel();
      std::lock_guard lock(self->sessions_mutex_);
      for (auto& weak : self->sessions_) {
        if (auto session = weak.lock()) session->close_if_idle();
      }
      std::lock_guard websockets_lock(self->shared_->websockets_mutex);
      for (auto& weak : self->shared_->websockets) {
        if (auto connection = weak.lock()) connection->close("the server is stopping");
      }
    });
  }

  ServerStats stats() const {
    return {shared_->sessions.load(), shared_->refused.load(), shared_->accept_errors.load(),
            shared_->overloaded.load()};
  }

 private:
  void accept() {
    acceptor_.async_accept(asio::make_strand(io_),
                           [self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
                             self->on_accept(ec, std::move(socket));
                           });
  }

  void on_accept(beast::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted || shared_->stopping.load()) return;
    if (ec) return back_off(ec);
    beast::error_code ignored;
    socket.set_option(tcp::no_delay(true), ignored);
    const auto remote = socket.remote_endpoint(ignored).address().to_string();
    if (!admit(remote)) {
      ++shared_->refused;
      refuse_connection(std::move(socket));
    } else {
      auto session = std::make_shared<Session>(std::move(socket), shared_, remote);
      remember(session);
      session->start();
    }
    accept();
  }

  // Out of file descriptors (or another accept failure): wait a little instead of spinning, and
  // say so at most once a second.
  void back_off(const beast::error_code& ec) {
    ++shared_->accept_errors;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_warning_ > std::chrono::seconds(1)) {
      spdlog::warn("accept failed: {} ({} failures so far); backing off", ec.message(),
                   shared_->accept_errors.load());
      last_warning_ = now;
    }
    backoff_.expires_after(kAcceptBackoff);
    backoff_.async_wait([self = shared_from_this()](const beast::error_code& error) {
      if (!error && !self->shared_->stopping.load()) self->accept();
    });
  }

  bool admit(const std::string& remote) {
    std::lock_guard lock(shared_->clients_mutex);
    auto& count = shared_->per_client[remote];
    if (shared_->sessions.load() >= shared_->options.max_sessions ||
        count >= shared_->options.max_sessions_per_client) {
      if (count == 0) shared_->per_client.erase(remote);
      return false;
    }
    ++count;
    ++shared_->sessions;
    return true;
  }

  void remember(const std::shared_ptr<Session>& session) {
    std::lock_guard lock(sessions_mutex_);
    std::erase_if(sessions_, [](const std::weak_ptr<Session>& s) { return s.expired(); });
    sessions_.push_back(session);
  }

  // Over a connection limit: a short 503 and close, without reading the request.
  static void refuse_connection(tcp::socket socket) {
    static const std::string kRefusal = [] {
      const std::string body = api::error_body(
          Error(ErrorCode::too_many_connections, "too many open connections; retry later"));
      return "HTTP/1.1 429 Too Many Requests\r\nContent-Type: application/json\r\n"
             "Retry-After: 1\r\nConnection: close\r\nContent-Length: " +
             std::to_string(body.size()) + "\r\n\r\n" + body;
    }();
    auto shared_socket = std::make_shared<tcp::socket>(std::move(socket));
    asio::async_write(*shared_socket, asio::buffer(kRefusal),
                      [shared_socket](beast::error_code, std::size_t) {
                        beast::error_code ignored;
                        shared_socket->shutdown(tcp::socket::shutdown_both, ignored);
                        shared_socket->close(ignored);
                      });
  }

  asio::io_context& io_;
  tcp::acceptor acceptor_;
  asio::steady_timer backoff_;
  std::shared_ptr<Shared> shared_;
  std::chrono::steady_clock::time_point last_warning_;
  std::mutex sessions_mutex_;
  std::vector<std::weak_ptr<Session>> sessions_;
};

HttpServer::HttpServer(asio::io_context& io, ServerOptions options, const Router& router)
    : listener_(std::make_shared<Listener>(io, std::move(options), router)) {}

HttpServer::~HttpServer() = default;

unsigned short HttpServer::port() const { return listener_->port(); }
void HttpServer::start() { listener_->start(); }
void HttpServer::stop() { listener_->stop(); }
ServerStats HttpServer::stats() const { return listener_->stats(); }

}  // namespace porthos::http
