#pragma once
// The HTTP layer's view of a request and a response, independent of Beast, so route handlers stay
// plain functions. A handler answers through a Responder, exactly once, from any thread; a
// Responder dropped without an answer answers 500 itself (see server.cpp).

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "porthos/api/error.hpp"

namespace porthos::http {

enum class Method { get, post, put, del, options, other };
std::string_view to_string(Method method);

struct Request {
  Method method = Method::get;
  std::string target;                         // as sent
  std::string path;                           // percent-decoded, without the query
  std::vector<std::string> segments;          // the path's segments, each decoded on its own
  std::map<std::string, std::string> query;   // decoded query parameters
  std::map<std::string, std::string> params;  // path parameters, filled by the router
  std::string body;
  std::string content_type;  // media type only, lower case, no parameters
  // Header fields, names in lower case, in the order sent (repeated fields kept).
  std::vector<std::pair<std::string, std::string>> headers;
  std::string remote_address;

  // Query parameter `key` or empty.
  const std::string* query_value(const std::string& key) const;
  // The first value of header `name` (lower case), or nullopt.
  std::optional<std::string> header(std::string_view name) const;
  std::size_t header_count(std::string_view name) const;
};

struct Response {
  unsigned status = 200;
  std::string content_type = "application/json";
  std::string body;
  // When set, the body instead of `body`: a document many answers share (the state), sent
  // without a copy.
  std::shared_ptr<const std::string> shared_body;
  std::vector<std::pair<std::string, std::string>> headers;

  // The bytes the body holds, whichever of the two carries them.
  std::string_view payload() const { return shared_body ? *shared_body : body; }

  static Response json(const nlohmann::json& body, unsigned status = 200);
  static Response error(const Error& error);
  static Response bytes(std::string body, std::string content_type);
  static Response shared(std::shared_ptr<const std::string> body, std::string content_type);
};

using Responder = std::function<void(Response)>;
using Handler = std::function<void(const Request&, const Responder&)>;

// Splits "/a/b?x=1&y=%20" into the path (decoded), its segments (split before decoding, so %2F
// stays inside a segment) and the query; Error malformed_http on bad percent-encoding, bytes that
// are not UTF-8 after decoding, control characters, or a query key given twice.
void parse_target(std::string_view target, Request& request);

// True when `text` is valid UTF-8 without NUL or other C0 control characters.
bool is_clean_utf8(std::string_view text);

}  // namespace porthos::http
