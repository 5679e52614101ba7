#pragma once
// Maps (method, path) to handlers. Paths are patterns like "/v1/jobs/{id}"; an unknown path is a
// 404, a known path with another method a 405 naming the allowed ones. Handler exceptions become
// JSON errors (Error keeps its status; anything else is a 500), never a dropped request.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "http/message.hpp"

namespace porthos::http {

class Router {
 public:
  static constexpr std::size_t kDefaultBodyLimit = 1 << 20;  // 1 MiB

  void add(Method method, std::string pattern, Handler handler,
           std::size_t body_limit = kDefaultBodyLimit);

  void dispatch(Request request, Responder respond) const;
  // The largest body accepted for `path` (before the body is read).
  std::size_t body_limit(std::string_view path) const;

 private:
  struct Route {
    Method method;
    std::vector<std::string> segments;  // "{name}" segments capture
    Handler handler;
    std::size_t body_limit;
  };
  static bool match(const Route& route, const std::vector<std::string>& segments,
                    std::map<std::string, std::string>* params);

  std::vector<Route> routes_;
};

std::vector<std::string> split_path(std::string_view path);

}  // namespace porthos::http
