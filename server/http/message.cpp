#include "http/message.hpp"

#include <algorithm>

namespace porthos::http {

std::string_view to_string(Method method) {
  switch (method) {
    case Method::get:
      return "GET";
    case Method::post:
      return "POST";
    case Method::put:
      return "PUT";
    case Method::del:
      return "DELETE";
    case Method::options:
      return "OPTIONS";
    case Method::other:
      break;
  }
  return "OTHER";
}

const std::string* Request::query_value(const std::string& key) const {
  const auto it = query.find(key);
  return it == query.end() ? nullptr : &it->second;
}

std::optional<std::string> Request::header(std::string_view name) const {
  for (const auto& [key, value] : headers) {
    if (key == name) return value;
  }
  return std::nullopt;
}

std::size_t Request::header_count(std::string_view name) const {
  return static_cast<std::size_t>(std::count_if(
      headers.begin(), headers.end(), [&](const auto& field) { return field.first == name; }));
}

Response Response::json(const nlohmann::json& body, unsigned status) {
  Response response;
  response.status = status;
  response.body = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return response;
}

Response Response::error(const Error& error) {
  Response response;
  response.status = static_cast<unsigned>(api::http_status(error));
  response.body = api::error_body(error);
  // Full queues and an overloaded server: the client may retry, and is told when (RFC 9110 10.2.3).
  if (response.status == 429 || error.code() == ErrorCode::overloaded) {
    response.headers.emplace_back("Retry-After", "1");
  }
  if (error.code() == ErrorCode::upgrade_required) {  // RFC 9110 15.5.22
    response.headers.emplace_back("Upgrade", "websocket");
    response.headers.emplace_back("Connection", "Upgrade");
  }
  return response;
}

Response Response::bytes(std::string body, std::string content_type) {
  Response response;
  response.body = std::move(body);
  response.content_type = std::move(content_type);
  return response;
}

Response Response::shared(std::shared_ptr<const std::string> body, std::string content_type) {
  Response response;
  response.shared_body = std::move(body);
  response.content_type = std::move(content_type);
  return response;
}

bool is_clean_utf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) return false;
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t extra = 0;
    unsigned min = 0;
    if ((c & 0xe0) == 0xc0) {
      extra = 1;
      min = 0x80;
    } else if ((c & 0xf0) == 0xe0) {
      extra = 2;
      min = 0x800;
    } else if ((c & 0xf8) == 0xf0) {
      extra = 3;
      min = 0x10000;
    } else {
      return false;
    }
    if (i + extra >= text.size()) return false;
    unsigned code = c & (0x3f >> extra);
    for (std::size_t k = 1; k <= extra; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      if ((next & 0xc0) != 0x80) return false;
      code = (code << 6) | (next & 0x3f);
    }
    if (code < min || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) return false;
    i += extra + 1;
  }
  return true;
}

namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

[[noreturn]] void malformed(const std::string& what) {
  throw Error(ErrorCode::malformed_http, what);
}

std::string decode(std::string_view in, bool plus_is_space) {
  std::string out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const char c = in[i];
    if (c == '%') {
      if (i + 2 >= in.size()) malformed("bad percent-encoding in the request target");
      const int hi = hex_value(in[i + 1]);
      const int lo = hex_value(in[i + 2]);
      if (hi < 0 || lo < 0) malformed("bad percent-encoding in the request target");
      out.push_back(static_cast<char>(hi * 16 + lo));
      i += 2;
    } else if (c == '+' && plus_is_space) {
      out.push_back(' ');
    } else {
      out.push_back(c);
    }
  }
  if (!is_clean_utf8(out)) {
    malformed("the request target holds bytes that are not UTF-8 text (or control characters)");
  }
  return out;
}

}  // namespace

void parse_target(std::string_view target, Request& request) {
  const auto question = target.find('?');
  const std::string_view raw_path = target.substr(0, question);
  request.segments.clear();
  std::size_t start = 0;
  while (start <= raw_path.size()) {
    const auto slash = raw_path.find('/', start);
    const auto end = slash == std::string_view::npos ? raw_path.size() : slash;
    if (end > start) request.segments.push_back(decode(raw_path.substr(start, end - start), false));
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  request.path = decode(raw_path, false);
  request.query.clear();
  if (question == std::string_view::npos) return;
  std::string_view rest = target.substr(question + 1);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string_view pair = rest.substr(0, amp);
    rest = amp == std::string_view::npos ? std::string_view{} : rest.substr(amp + 1);
    if (pair.empty()) continue;
    const auto eq = pair.find('=');
    std::string key = decode(pair.substr(0, eq), true);
    std::string value = eq == std::string_view::npos ? "" : decode(pair.substr(eq + 1), true);
    if (!request.query.emplace(std::move(key), std::move(value)).second) {
      malformed("query parameter '" + std::string(pair.substr(0, eq)) + "' is given twice");
    }
  }
}

}  // namespace porthos::http
