#pragma once
// The HTTP layer's view of a request and a response, independent of Beast, so route handlers stay
// plain functions. A handler answers through a Responder, exactly once, from any thread.

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "porthos/api/error.hpp"

namespace porthos::http {

enum class Method { get, post, put, del, other };
std::string_view to_string(Method method);

struct Request {
  Method method = Method::get;
  std::string path;                           // percent-decoded, without the query
  std::map<std::string, std::string> query;   // decoded query parameters
  std::map<std::string, std::string> params;  // path parameters, filled by the router
  std::string body;
  std::string content_type;

  // Query parameter `key` or empty.
  const std::string* query_value(const std::string& key) const;
};

struct Response {
  unsigned status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;

  static Response json(const nlohmann::json& body, unsigned status = 200);
  static Response error(const Error& error);
  static Response bytes(std::string body, std::string content_type);
};

using Responder = std::function<void(Response)>;
using Handler = std::function<void(const Request&, Responder)>;

// Splits "/a/b?x=1&y=%20" into a decoded path and query map; false on bad percent-encoding.
bool parse_target(std::string_view target, std::string& path,
                  std::map<std::string, std::string>& query);

}  // namespace porthos::http
