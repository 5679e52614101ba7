#include "http/access_policy.hpp"

#include <algorithm>
#include <cctype>

namespace porthos::http {

namespace {

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool contains(const std::vector<std::string>& list, const std::string& value) {
  const std::string wanted = lower(value);
  return std::any_of(list.begin(), list.end(),
                     [&](const std::string& entry) { return lower(entry) == wanted; });
}

bool origin_allowed(const AccessPolicy& policy, const std::string& origin) {
  if (contains(policy.origins, origin)) return true;
  for (const auto& host : policy.hosts) {
    if (lower("http://" + host) == lower(origin)) return true;
  }
  return false;
}

std::optional<Error> check_host(const AccessPolicy& policy, const Request& request) {
  const auto count = request.header_count("host");
  if (count == 0) return Error(ErrorCode::missing_host, "the request has no Host header");
  if (count > 1) return Error(ErrorCode::bad_host, "the request has more than one Host header");
  const auto host = *request.header("host");
  if (!contains(policy.hosts, host)) {
    return Error(ErrorCode::bad_host, "Host '" + host +
                                          "' is not one this server answers to (start it with "
                                          "--allow-host to add one)");
  }
  return std::nullopt;
}

// A request a page of another origin made: refused unless that origin is allowed. Top-level
// navigations (a link followed) read only, and are let through.
std::optional<Error> check_origin(const AccessPolicy& policy, const Request& request) {
  const auto origin = request.header("origin");
  const auto site = request.header("sec-fetch-site").value_or("");
  const bool navigation =
      request.method == Method::get && request.header("sec-fetch-mode").value_or("") == "navigate";
  if (origin && !origin_allowed(policy, *origin) && !navigation) {
    return Error(ErrorCode::forbidden_origin,
                 "requests from pages at " + *origin + " are refused (--allow-origin allows one)");
  }
  if (!origin && (site == "cross-site" || site == "same-site") && !navigation) {
    return Error(ErrorCode::forbidden_origin, "cross-site requests are refused");
  }
  return std::nullopt;
}

std::optional<Error> check_token(const AccessPolicy& policy, const Request& request,
                                 bool query_token) {
  if (policy.token.empty()) return std::nullopt;
  const auto authorization = request.header("authorization");
  constexpr std::string_view kBearer = "Bearer ";
  if (authorization && authorization->size() > kBearer.size() &&
      lower(authorization->substr(0, kBearer.size())) == "bearer " &&
      constant_time_equal(authorization->substr(kBearer.size()), policy.token)) {
    return std::nullopt;
  }
  if (query_token) {
    if (const auto* token = request.query_value("token");
        token != nullptr && constant_time_equal(*token, policy.token)) {
      return std::nullopt;
    }
  }
  return Error(ErrorCode::unauthorized, authorization ? "the bearer token is not valid"
                                                      : "this server needs 'Authorization: "
                                                        "Bearer <token>'");
}

}  // namespace

bool constant_time_equal(const std::string& a, const std::string& b) {
  unsigned char difference = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = static_cast<unsigned char>(i < a.size() ? a[i] : 0);
    const auto y = static_cast<unsigned char>(i < b.size() ? b[i] : 0);
    difference |= static_cast<unsigned char>(x ^ y);
  }
  return difference == 0;
}

std::vector<std::string> default_hosts(const std::string& address, unsigned short port,
                                       const std::vector<std::string>& extra) {
  std::vector<std::string> names = {"127.0.0.1", "localhost", "[::1]"};
  if (address != "0.0.0.0" && address != "::" && address != "127.0.0.1") {
    names.push_back(address.find(':') != std::string::npos ? "[" + address + "]" : address);
  }
  std::vector<std::string> hosts;
  const std::string suffix = ":" + std::to_string(port);
  for (const auto& name : names) {
    hosts.push_back(name + suffix);
    if (port == 80) hosts.push_back(name);
  }
  for (const auto& entry : extra) {
    const bool has_port = entry.rfind(':') != std::string::npos && entry.back() != ']';
    hosts.push_back(has_port ? entry : entry + suffix);
    if (!has_port && port == 80) hosts.push_back(entry);
  }
  return hosts;
}

std::optional<Error> check_access(const AccessPolicy& policy, const Request& request,
                                  bool public_route, bool query_token) {
  if (auto error = check_host(policy, request)) return error;
  if (auto error = check_origin(policy, request)) return error;
  if (public_route) return std::nullopt;
  return check_token(policy, request, query_token);
}

}  // namespace porthos::http
