// HTTP load: N keep-alive clients poll a route as fast as they can for T seconds against a running
// porthos-server. Prints latency percentiles, throughput, and the simulation's real-time factor
// over the run (from sim_time, and the server's own measurement sampled during the run).
// With 0 clients it only watches the real-time factor.
//
//   porthos-bench-http PORT [clients=16] [seconds=10] [path=/v1/state] [threads|events]
//
// threads (the default): a blocking client thread per connection. events: one thread drives every
// connection, each with one request in flight (as `wrk -t1 -cN` does), so the load generator does
// not put N more runnable threads on the machine's cores; the latency is then more nearly the
// server's.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

namespace beast = boost::beast;
namespace http = boost::beast::http;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

class Connection {
 public:
  explicit Connection(unsigned short port)
      : host_("127.0.0.1:" + std::to_string(port)), socket_(io_) {
    tcp::resolver resolver(io_);
    asio::connect(socket_, resolver.resolve("127.0.0.1", std::to_string(port)));
    socket_.set_option(tcp::no_delay(true));
  }

  std::string get(const std::string& path) {
    http::request<http::empty_body> request(http::verb::get, path, 11);
    request.set(http::field::host, host_);  // the server checks it (DNS rebinding)
    http::write(socket_, request);
    http::response<http::string_body> response;
    http::read(socket_, buffer_, response);
    if (response.result_int() != 200)
      throw std::runtime_error("status " + std::to_string(response.result_int()));
    return std::move(response.body());
  }

 private:
  std::string host_;
  asio::io_context io_;
  tcp::socket socket_;
  beast::flat_buffer buffer_;
};

// One keep-alive connection of the event-driven load: send, read the response, record, repeat.
class EventClient {
 public:
  EventClient(asio::io_context& io, unsigned short port, const std::string& path,
              const std::atomic<bool>& stop, std::vector<double>& latencies,
              std::atomic<long>& failures)
      : socket_(io), stop_(stop), latencies_(latencies), failures_(failures) {
    tcp::resolver resolver(io);
    asio::connect(socket_, resolver.resolve("127.0.0.1", std::to_string(port)));
    socket_.set_option(tcp::no_delay(true));
    request_ = http::request<http::empty_body>(http::verb::get, path, 11);
    request_.set(http::field::host, "127.0.0.1:" + std::to_string(port));
  }

  void send() {
    if (stop_.load(std::memory_order_relaxed)) return;
    started_ = Clock::now();
    http::async_write(socket_, request_, [this](beast::error_code error, std::size_t) {
      if (error) return ++failures_, void();
      receive();
    });
  }

 private:
  void receive() {
    response_ = {};
    http::async_read(socket_, buffer_, response_, [this](beast::error_code error, std::size_t) {
      if (error || response_.result_int() != 200) return ++failures_, void();
      latencies_.push_back(
          std::chrono::duration<double, std::milli>(Clock::now() - started_).count());
      send();
    });
  }

  tcp::socket socket_;
  const std::atomic<bool>& stop_;
  std::vector<double>& latencies_;  // the driving thread's only
  std::atomic<long>& failures_;
  http::request<http::empty_body> request_;
  http::response<http::string_body> response_;
  beast::flat_buffer buffer_;
  Clock::time_point started_;
};

// The event-driven load on one thread until `stop`.
std::thread start_event_clients(unsigned short port, int clients, const std::string& path,
                                const std::atomic<bool>& stop, std::mutex& mutex,
                                std::vector<double>& latencies, std::atomic<long>& failures) {
  return std::thread([=, &stop, &mutex, &latencies, &failures] {
    asio::io_context io;
    std::vector<double> local;
    local.reserve(500000);
    std::vector<std::unique_ptr<EventClient>> connections;
    try {
      for (int c = 0; c < clients; ++c) {
        connections.push_back(std::make_unique<EventClient>(io, port, path, stop, local, failures));
      }
      for (auto& connection : connections) connection->send();
      io.run();
    } catch (const std::exception&) {
      ++failures;
    }
    std::lock_guard lock(mutex);
    latencies.insert(latencies.end(), local.begin(), local.end());
  });
}

double percentile(std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const auto index = static_cast<std::size_t>(p * (sorted.size() - 1));
  return sorted[index];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PORT [clients] [seconds] [path]\n", argv[0]);
    return 2;
  }
  const auto port = static_cast<unsigned short>(std::atoi(argv[1]));
  const int clients = argc > 2 ? std::atoi(argv[2]) : 16;
  const double seconds = argc > 3 ? std::atof(argv[3]) : 10.0;
  const std::string path = argc > 4 ? argv[4] : "/v1/state";
  const bool events = argc > 5 && std::string(argv[5]) == "events";

  Connection probe(port);
  const auto sim_time = [&] {
    return nlohmann::json::parse(probe.get("/v1/state"))["sim_time"].get<double>();
  };

  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::vector<double> latencies;  // ms
  std::atomic<long> failures{0};

  std::vector<std::thread> threads;
  if (events && clients > 0) {
    threads.push_back(start_event_clients(port, clients, path, stop, mutex, latencies, failures));
  }
  for (int c = 0; c < (events ? 0 : clients); ++c) {
    threads.emplace_back([&] {
      std::vector<double> local;
      local.reserve(200000);
      try {
        Connection connection(port);
        while (!stop.load(std::memory_order_relaxed)) {
          const auto start = Clock::now();
          connection.get(path);
          local.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
        }
      } catch (const std::exception&) {
        ++failures;
      }
      std::lock_guard lock(mutex);
      latencies.insert(latencies.end(), local.begin(), local.end());
    });
  }

  const double sim0 = sim_time();
  const auto wall0 = Clock::now();
  std::vector<double> reported;  // the server's own real_time_factor, sampled
  while (std::chrono::duration<double>(Clock::now() - wall0).count() < seconds) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    reported.push_back(
        nlohmann::json::parse(probe.get("/v1/state"))["real_time_factor"].get<double>());
  }
  const double sim1 = sim_time();
  const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
  stop = true;
  for (auto& t : threads) t.join();

  std::sort(latencies.begin(), latencies.end());
  std::sort(reported.begin(), reported.end());
  std::printf("%d clients (%s), %.1f s, GET %s\n", clients,
              events ? "one event-driven thread" : "a thread each", wall, path.c_str());
  std::printf("requests %zu (%ld failed clients), throughput %.0f req/s\n", latencies.size(),
              failures.load(), latencies.size() / wall);
  std::printf("latency ms: p50 %.3f  p90 %.3f  p99 %.3f  max %.3f\n", percentile(latencies, 0.50),
              percentile(latencies, 0.90), percentile(latencies, 0.99),
              latencies.empty() ? 0.0 : latencies.back());
  std::printf(
      "real-time factor over the run %.4f (sim %.3f s / wall %.3f s); server-measured "
      "min %.4f median %.4f\n",
      (sim1 - sim0) / wall, sim1 - sim0, wall, reported.empty() ? 0.0 : reported.front(),
      percentile(reported, 0.5));
  return failures.load() == 0 ? 0 : 1;
}
