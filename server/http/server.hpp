#pragma once
// An asynchronous HTTP/1.1 server on Boost.Beast: a listener accepting connections and one session
// per connection (keep-alive, pipelined one request at a time, per-route body limits, idle
// timeouts). Handlers run on the I/O threads and answer through a Responder that may be called from
// any thread; the answer is written on the session's strand.

#include <memory>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include "http/router.hpp"

namespace porthos::http {

class Listener;

class HttpServer {
 public:
  HttpServer(boost::asio::io_context& io, const std::string& host, unsigned short port,
             const Router& router);
  ~HttpServer();

  // The bound port (useful with port 0).
  unsigned short port() const;
  void start();
  // Stops accepting; open sessions finish their current exchange and close.
  void stop();

 private:
  std::shared_ptr<Listener> listener_;
};

}  // namespace porthos::http
