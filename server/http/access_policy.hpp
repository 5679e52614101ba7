#pragma once
// Who may use the server: the Host a request names (against DNS rebinding), the Origin of the
// page that sent it (against cross-site requests) and, when a token is configured, its bearer
// token. The server controls a robot: a web page the user happens to open must not drive it.

#include <optional>
#include <string>
#include <vector>

#include "http/message.hpp"

namespace porthos::http {

struct AccessPolicy {
  std::string token;  // empty: no authentication
  // Host header values accepted ("127.0.0.1:8080"), compared without case.
  std::vector<std::string> hosts;
  // Origins of pages allowed to call ("http://127.0.0.1:8080"); the server's own origins (one per
  // accepted host) always are.
  std::vector<std::string> origins;
};

// The hosts a server bound to `address`:`port` answers as: 127.0.0.1, localhost, [::1] and the
// bound address (unless a wildcard), each with the port (and without it on port 80), plus `extra`
// ("name" for any port of this server, or "name:port").
std::vector<std::string> default_hosts(const std::string& address, unsigned short port,
                                       const std::vector<std::string>& extra);

// nullopt when `request` may proceed. `public_route`: no token needed (health).
// `query_token`: the route accepts the token as ?token= (WebSocket upgrades from browsers).
std::optional<Error> check_access(const AccessPolicy& policy, const Request& request,
                                  bool public_route, bool query_token = false);

// Compares two secrets in time that depends on their lengths only.
bool constant_time_equal(const std::string& a, const std::string& b);

}  // namespace porthos::http
