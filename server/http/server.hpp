#pragma once
// An asynchronous HTTP/1.1 server on Boost.Beast: a listener accepting connections (bounded in
// number, overall and per client; backing off when out of file descriptors) and one session per
// connection (keep-alive, one request at a time, strict framing, per-route body limits, idle and
// request timeouts, a global budget of response bytes in flight). Handlers run on the I/O threads
// and answer through a Responder that may be called from any thread, exactly once; the answer is
// written on the session's strand.

#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>

#include "http/access_policy.hpp"
#include "http/router.hpp"
#include "http/websocket.hpp"

namespace porthos::http {

struct ServerOptions {
  std::string host = "127.0.0.1";
  unsigned short port = 8080;
  AccessPolicy access;                   // hosts: from the bound address and port when empty
  std::vector<std::string> extra_hosts;  // --allow-host
  std::size_t max_sessions = 256;        // open connections at most
  std::size_t max_sessions_per_client = 64;
  std::chrono::milliseconds idle_timeout{15000};         // for the next request on a connection
  std::chrono::milliseconds request_timeout{30000};      // to read one request, or write one answer
  std::size_t response_budget = std::size_t{256} << 20;  // bytes of answers being written
  WebSocketLimits websocket;
};

struct ServerStats {
  std::size_t sessions = 0;             // open now
  std::size_t refused_connections = 0;  // over a limit
  std::size_t accept_errors = 0;        // e.g. out of file descriptors
  std::size_t overloaded = 0;           // answers replaced by 503 for the response budget
};

class Listener;

class HttpServer {
 public:
  HttpServer(boost::asio::io_context& io, ServerOptions options, const Router& router);
  ~HttpServer();

  // The bound port (useful with port 0).
  unsigned short port() const;
  void start();
  // Stops accepting; idle connections close, busy ones after their current exchange.
  void stop();
  ServerStats stats() const;

 private:
  std::shared_ptr<Listener> listener_;
};

}  // namespace porthos::http
