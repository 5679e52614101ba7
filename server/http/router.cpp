#include "http/router.hpp"

#include <algorithm>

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

void Router::add(Method method, const std::string& pattern, Handler handler, RouteOptions options) {
  routes_.push_back({method, split_path(pattern), std::move(handler), std::move(options)});
}

void Router::add_websocket(const std::string& pattern, WebSocketRoute route) {
  RouteOptions options;
  options.query_token = true;
  add(
      Method::get, pattern,
      [pattern](const Request&, const Responder&) {
        throw Error(ErrorCode::upgrade_required,
                    pattern + " is a WebSocket: connect with a WebSocket client (ws://)");
      },
      options);
  websockets_.emplace_back(routes_.back(), std::move(route));
}

const WebSocketRoute* Router::websocket(const std::vector<std::string>& segments) const {
  for (const auto& [route, websocket] : websockets_) {
    if (match(route, segments, nullptr)) return &websocket;
  }
  return nullptr;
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

const RouteOptions* Router::options(Method method, const std::vector<std::string>& segments) const {
  for (const auto& route : routes_) {
    if (route.method == method && match(route, segments, nullptr)) return &route.options;
  }
  return nullptr;
}

std::size_t Router::max_body_limit() const {
  std::size_t limit = RouteOptions::kDefaultBodyLimit;
  for (const auto& route : routes_) limit = std::max(limit, route.options.body_limit);
  return limit;
}

void Router::run(const Route& route, Request request, const Responder& respond) {
  if (!request.body.empty() && request.content_type != route.options.body_type) {
    respond(Response::error(Error(
        ErrorCode::unsupported_media_type,
        "this route takes a body of type " + route.options.body_type + ", not '" +
            (request.content_type.empty() ? std::string("none") : request.content_type) +
            "' (curl: --json '{...}' or -H 'Content-Type: " + route.options.body_type + "')")));
    return;
  }
  try {
    route.handler(request, respond);
  } catch (const Error& error) {
    respond(Response::error(error));
  } catch (const std::exception& error) {
    spdlog::error("{} {} failed: {}", to_string(request.method), request.path, error.what());
    respond(Response::error(Error(ErrorCode::internal, error.what())));
  } catch (...) {
    spdlog::error("{} {} failed with an unknown exception", to_string(request.method),
                  request.path);
    respond(Response::error(Error(ErrorCode::internal, "unknown failure")));
  }
}

void Router::dispatch(Request request, const Responder& respond) const {
  std::string allowed;
  for (const auto& route : routes_) {
    std::map<std::string, std::string> params;
    if (!match(route, request.segments, &params)) continue;
    if (route.method != request.method) {
      if (!allowed.empty()) allowed += ", ";
      allowed += to_string(route.method);
      continue;
    }
    request.params = std::move(params);
    run(route, std::move(request), respond);
    return;
  }
  if (!allowed.empty()) {
    Response response;
    if (request.method == Method::options) {
      response.status = 204;
      response.content_type.clear();
    } else {
      response =
          Response::error(Error(ErrorCode::method_not_allowed,
                                std::string(to_string(request.method)) + " is not allowed on " +
                                    request.path + " (allowed: " + allowed + ")"));
    }
    response.headers.emplace_back("Allow", allowed + ", OPTIONS");
    respond(std::move(response));
    return;
  }
  respond(Response::error(Error(ErrorCode::unknown_route, "no route for " + request.path)));
}

}  // namespace porthos::http
