#pragma once
// Maps (method, path) to handlers. Paths are patterns like "/v1/jobs/{id}", matched segment by
// segment on the request's decoded segments (so an encoded '/' stays inside its segment). An
// unknown path is a 404, a known path with another method a 405 naming the allowed ones, OPTIONS a
// 204 with them; a body of another media type than the route's is a 415. Handler exceptions
// become JSON errors (porthos::Error keeps its code; anything else is a 500), never a dropped
// request.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "http/message.hpp"
#include "http/websocket.hpp"

namespace porthos::http {

struct RouteOptions {
  static constexpr std::size_t kDefaultBodyLimit = 1 << 20;  // 1 MiB
  std::size_t body_limit = kDefaultBodyLimit;
  // The media type a non-empty body must have.
  std::string body_type = "application/json";
  bool public_route = false;  // answered without the bearer token (health)
  bool query_token = false;   // the token may come as ?token= (WebSocket routes, for browsers)
};

class Router {
 public:
  void add(Method method, const std::string& pattern, Handler handler, RouteOptions options = {});

  // A WebSocket route: upgrade requests go to `route`; a plain GET is a 426 upgrade_required.
  void add_websocket(const std::string& pattern, WebSocketRoute route);

  // Takes the request (a session moves its own in: no copy per request).
  void dispatch(Request request, const Responder& respond) const;
  // The WebSocket route `segments` name, or nullptr.
  const WebSocketRoute* websocket(const std::vector<std::string>& segments) const;

  // The options of the route `segments` name with `method`, or nullptr.
  const RouteOptions* options(Method method, const std::vector<std::string>& segments) const;
  // The largest body any route accepts (the parser's limit until the route is known).
  std::size_t max_body_limit() const;

 private:
  struct Route {
    Method method;
    std::vector<std::string> segments;  // "{name}" segments capture
    Handler handler;
    RouteOptions options;
  };
  static bool match(const Route& route, const std::vector<std::string>& segments,
                    std::map<std::string, std::string>* params);
  static void run(const Route& route, Request request, const Responder& respond);

  std::vector<Route> routes_;
  std::vector<std::pair<Route, WebSocketRoute>> websockets_;  // their Route: the GET's
};

std::vector<std::string> split_path(std::string_view path);

}  // namespace porthos::http
