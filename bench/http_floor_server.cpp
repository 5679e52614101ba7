// The floor under the /v1/state benchmark: about the least an HTTP/1.1 keep-alive server on Asio
// does per request on this machine. It answers every request with the same bytes (a document
// read from a file: a /v1/state answer saved from a running server), finding only the blank line
// that ends each request: no parsing, routing, checks, simulation or perception, on the same
// I/O thread count and per-connection strands as porthos-server. porthos-server's figures beside
// it, in the same run, are its cost above the machine's own (loopback, the load generator).
//
//   porthos-bench-http-floor FILE [threads=2]      prints "listening on 127.0.0.1:PORT"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/write.hpp>

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(tcp::socket socket, const std::string& answer)
      : socket_(std::move(socket)), answer_(answer) {}

  void read() {
    socket_.async_read_some(asio::buffer(chunk_), [self = shared_from_this()](
                                                      boost::system::error_code ec, std::size_t n) {
      if (ec) return;
      self->pending_.append(self->chunk_.data(), n);
      self->answer_next();
    });
  }

 private:
  void answer_next() {
    const auto end = pending_.find("\r\n\r\n");
    if (end == std::string::npos) return read();
    pending_.erase(0, end + 4);
    asio::async_write(socket_, asio::buffer(answer_),
                      [self = shared_from_this()](boost::system::error_code ec, std::size_t) {
                        if (!ec) self->answer_next();
                      });
  }

  tcp::socket socket_;
  const std::string& answer_;
  std::array<char, 4096> chunk_{};
  std::string pending_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: porthos-bench-http-floor FILE [threads=2]\n");
    return 2;
  }
  std::ifstream file(argv[1], std::ios::binary);
  const std::string body((std::istreambuf_iterator<char>(file)), {});
  if (!file && !file.eof()) {
    std::fprintf(stderr, "cannot read %s\n", argv[1]);
    return 2;
  }
  const int threads = argc > 2 ? std::max(1, std::atoi(argv[2])) : 2;
  // The fields porthos-server sends with a JSON answer, so both put the same bytes on the wire.
  const std::string answer =
      "HTTP/1.1 200 OK\r\nServer: porthos\r\nContent-Type: application/json\r\n"
      "X-Content-Type-Options: nosniff\r\nContent-Length: " +
      std::to_string(body.size()) + "\r\n\r\n" + body;

  asio::io_context io(threads);
  tcp::acceptor acceptor(io, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  std::function<void()> accept = [&] {
    acceptor.async_accept(asio::make_strand(io),
                          [&](boost::system::error_code ec, tcp::socket socket) {
                            if (!ec) {
                              socket.set_option(tcp::no_delay(true), ec);
                              std::make_shared<Connection>(std::move(socket), answer)->read();
                            }
                            accept();
                          });
  };
  accept();
  std::cout << "listening on 127.0.0.1:" << acceptor.local_endpoint().port() << std::endl;
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back([&io] { io.run(); });
  io.run();
  for (auto& thread : pool) thread.join();
}
