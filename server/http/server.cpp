#include "http/server.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <optional>

#include <spdlog/spdlog.h>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/version.hpp>

namespace porthos::http {

namespace beast = boost::beast;
namespace bhttp = boost::beast::http;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

constexpr auto kIdleTimeout = std::chrono::seconds(60);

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
    default:
      return Method::other;
  }
}

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, const Router& router, std::shared_ptr<std::atomic<bool>> stopping)
      : stream_(std::move(socket)), router_(router), stopping_(std::move(stopping)) {}

  void start() {
    asio::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read_header(); });
  }

 private:
  void read_header() {
    parser_.emplace();
    parser_->header_limit(16 * 1024);
    parser_->body_limit(Router::kDefaultBodyLimit);
    stream_.expires_after(kIdleTimeout);
    bhttp::async_read_header(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_header(ec); });
  }

  void on_header(beast::error_code ec) {
    if (ec) return fail_read(ec);
    const auto& header = parser_->get();
    std::string path;
    std::map<std::string, std::string> query;
    const std::size_t limit = parse_target(to_std(header.target()), path, query)
                                  ? router_.body_limit(path)
                                  : Router::kDefaultBodyLimit;
    parser_->body_limit(limit);
    if (const auto length = parser_->content_length(); length && *length > limit) {
      return fail_read(bhttp::error::body_limit);
    }
    if (beast::iequals(header[bhttp::field::expect], "100-continue")) {
      // curl waits for this before sending bodies over 1 KiB.
      auto continue_response =
          std::make_shared<bhttp::response<bhttp::empty_body>>(bhttp::status::continue_, 11);
      bhttp::async_write(
          stream_, *continue_response,
          [self = shared_from_this(), continue_response](beast::error_code ec, std::size_t) {
            if (ec) return self->close();
            self->read_body();
          });
      return;
    }
    read_body();
  }

  void read_body() {
    bhttp::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_request(ec); });
  }

  void fail_read(beast::error_code ec) {
    if (ec == bhttp::error::end_of_stream || ec == beast::error::timeout ||
        ec == asio::error::operation_aborted || ec == asio::error::connection_reset) {
      return close();
    }
    if (ec == bhttp::error::body_limit) {
      return send_and_close(Response::error(
          Error(ErrorCode::payload_too_large, "request body exceeds the limit for this route")));
    }
    if (ec == bhttp::error::header_limit) {
      return send_and_close(
          Response::error(Error(ErrorCode::headers_too_large, "request headers exceed 16 KiB")));
    }
    send_and_close(Response::error(
        Error(ErrorCode::malformed_http, "malformed HTTP request: " + ec.message())));
  }

  void on_request(beast::error_code ec) {
    if (ec) return fail_read(ec);
    auto request = parser_->release();
    keep_alive_ = request.keep_alive() && !stopping_->load();
    version_ = request.version();

    Request converted;
    converted.method = to_method(request.method());
    if (!parse_target(to_std(request.target()), converted.path, converted.query)) {
      return send(Response::error(
          Error(ErrorCode::malformed_http, "bad percent-encoding in the request target")));
    }
    converted.content_type = std::string(request[bhttp::field::content_type]);
    converted.body = std::move(request.body());

    // The responder may run on any thread, possibly after this call returns; only the first call
    // counts.
    auto answered = std::make_shared<std::atomic<bool>>(false);
    router_.dispatch(std::move(converted), [self = shared_from_this(),
                                            answered](Response response) {
      if (answered->exchange(true)) return;
      asio::post(self->stream_.get_executor(), [self, response = std::move(response)]() mutable {
        self->send(std::move(response));
      });
    });
  }

  void send(Response response) {
    auto message = std::make_shared<bhttp::response<bhttp::string_body>>(
        static_cast<bhttp::status>(response.status), version_);
    message->set(bhttp::field::server, "porthos");
    message->set(bhttp::field::content_type, response.content_type);
    for (const auto& [name, value] : response.headers) message->set(name, value);
    message->body() = std::move(response.body);
    message->keep_alive(keep_alive_);
    message->prepare_payload();
    stream_.expires_after(kIdleTimeout);
    bhttp::async_write(stream_, *message,
                       [self = shared_from_this(), message](beast::error_code ec, std::size_t) {
                         if (ec || !self->keep_alive_) return self->close();
                         self->read_header();
                       });
  }

  void send_and_close(Response response) {
    keep_alive_ = false;
    lingering_ = true;
    send(std::move(response));
  }

  void close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    if (lingering_) return drain();
    stream_.close();
  }

  // After refusing a request mid-body, read and discard what the client still sends (for a few
  // seconds) so closing does not reset the connection before it has read the error.
  void drain() {
    stream_.expires_after(std::chrono::seconds(3));
    stream_.async_read_some(asio::buffer(drain_buffer_),
                            [self = shared_from_this()](beast::error_code ec, std::size_t) {
                              if (ec) return self->stream_.close();
                              self->drain();
                            });
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<bhttp::request_parser<bhttp::string_body>> parser_;
  const Router& router_;
  std::shared_ptr<std::atomic<bool>> stopping_;
  bool keep_alive_ = true;
  bool lingering_ = false;
  std::array<char, 16384> drain_buffer_{};
  unsigned version_ = 11;
};

}  // namespace

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  Listener(asio::io_context& io, const tcp::endpoint& endpoint, const Router& router)
      : io_(io),
        acceptor_(asio::make_strand(io)),
        router_(router),
        stopping_(std::make_shared<std::atomic<bool>>(false)) {
    acceptor_.open(endpoint.protocol());
    acceptor_.set_option(asio::socket_base::reuse_address(true));
    acceptor_.bind(endpoint);
    acceptor_.listen(asio::socket_base::max_listen_connections);
  }

  unsigned short port() const { return acceptor_.local_endpoint().port(); }

  void start() { accept(); }

  void stop() {
    stopping_->store(true);
    asio::post(acceptor_.get_executor(), [self = shared_from_this()] {
      beast::error_code ignored;
      self->acceptor_.close(ignored);
    });
  }

 private:
  void accept() {
    acceptor_.async_accept(asio::make_strand(io_),
                           [self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
                             self->on_accept(ec, std::move(socket));
                           });
  }

  void on_accept(beast::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted || stopping_->load()) return;
    if (ec) {
      spdlog::warn("accept failed: {}", ec.message());
    } else {
      beast::error_code ignored;
      socket.set_option(tcp::no_delay(true), ignored);
      std::make_shared<Session>(std::move(socket), router_, stopping_)->start();
    }
    accept();
  }

  asio::io_context& io_;
  tcp::acceptor acceptor_;
  const Router& router_;
  std::shared_ptr<std::atomic<bool>> stopping_;
};

HttpServer::HttpServer(asio::io_context& io, const std::string& host, unsigned short port,
                       const Router& router)
    : listener_(std::make_shared<Listener>(io, tcp::endpoint(asio::ip::make_address(host), port),
                                           router)) {}

HttpServer::~HttpServer() = default;

unsigned short HttpServer::port() const { return listener_->port(); }
void HttpServer::start() { listener_->start(); }
void HttpServer::stop() { listener_->stop(); }

}  // namespace porthos::http
