#include "http/router.hpp"

#include <spdlog/spdlog.h>

namespace porthos::http {

std::vector<std::string> split_path(std::string_view path) {
  std::vector<std::string> segments;
  std::size_t start = 0;
  while (start <= path.size()) {
    const auto slash = path.find('/', start);
    const auto end = slash == std::string_view::npos ? path.size() : slash;
    if (end > start) segments.emplace_back(path.substr(start, end - start));
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  return segments;
}

void Router::add(Method method, std::string pattern, Handler handler, std::size_t body_limit) {
  routes_.push_back({method, split_path(pattern), std::move(handler), body_limit});
}

bool Router::match(const Route& route, const std::vector<std::string>& segments,
                   std::map<std::string, std::string>* params) {
  if (route.segments.size() != segments.size()) return false;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string& pattern = route.segments[i];
    if (pattern.size() > 2 && pattern.front() == '{' && pattern.back() == '}') {
      if (params != nullptr) (*params)[pattern.substr(1, pattern.size() - 2)] = segments[i];
    } else if (pattern != segments[i]) {
      return false;
    }
  }
  return true;
}

std::size_t Router::body_limit(std::string_view path) const {
  const auto segments = split_path(path);
  std::size_t limit = 0;
  for (const auto& route : routes_) {
    if (match(route, segments, nullptr)) limit = std::max(limit, route.body_limit);
  }
  return limit == 0 ? kDefaultBodyLimit : limit;
}

void Router::dispatch(Request request, Responder respond) const {
  const auto segments = split_path(request.path);
  std::string allowed;
  for (const auto& route : routes_) {
    std::map<std::string, std::string> params;
    if (!match(route, segments, &params)) continue;
    if (route.method != request.method) {
      if (!allowed.empty()) allowed += ", ";
      allowed += to_string(route.method);
      continue;
    }
    request.params = std::move(params);
    try {
      route.handler(request, respond);
    } catch (const Error& error) {
      respond(Response::error(error));
    } catch (const std::exception& error) {
      spdlog::error("{} {} failed: {}", to_string(request.method), request.path, error.what());
      respond(Response::error(Error(ErrorCode::internal, error.what())));
    }
    return;
  }
  if (!allowed.empty()) {
    Response response =
        Response::error(Error(ErrorCode::method_not_allowed,
                              std::string(to_string(request.method)) + " is not allowed on " +
                                  request.path + " (allowed: " + allowed + ")"));
    response.headers.emplace_back("Allow", allowed);
    respond(std::move(response));
    return;
  }
  respond(Response::error(Error(ErrorCode::unknown_route, "no route for " + request.path)));
}

}  // namespace porthos::http
