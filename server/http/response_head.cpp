#include "http/response_head.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>
#include <string_view>

#include <boost/beast/http/status.hpp>

namespace porthos::http {

namespace {

bool is_token_char(unsigned char c) {  // RFC 9110 5.6.2 tchar
  if (c >= '0' && c <= '9') return true;
  if ((c | 0x20) >= 'a' && (c | 0x20) <= 'z') return true;
  return std::string_view("!#$%&'*+-.^_`|~").find(static_cast<char>(c)) != std::string_view::npos;
}

bool is_field_name(std::string_view name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return is_token_char(static_cast<unsigned char>(c));
  });
}

bool same_name(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return (x | 0x20) == (y | 0x20);
         });
}

// RFC 9110 5.5: a field value is visible characters, spaces and tabs (and obs-text).
bool is_field_value(std::string_view value) {
  return std::none_of(value.begin(), value.end(), [](char c) {
    const auto byte = static_cast<unsigned char>(c);
    return (byte < 0x20 && byte != '\t') || byte == 0x7f;
  });
}

void append_field(std::string& out, std::string_view name, std::string_view value) {
  if (!is_field_name(name)) {
    throw std::invalid_argument("response header name '" + std::string(name) + "' is not a token");
  }
  if (!is_field_value(value)) {
    throw std::invalid_argument("response header " + std::string(name) +
                                " holds a control character");
  }
  out.append(name).append(": ").append(value).append("\r\n");
}

void append_number(std::string& out, std::size_t value) {
  char digits[24];
  const auto end = std::to_chars(digits, digits + sizeof digits, value).ptr;
  out.append(digits, end);
}

}  // namespace

void write_response_head(std::string& out, const Response& response, std::size_t body_size,
                         unsigned version, bool keep_alive) {
  const unsigned status = response.status;
  // RFC 9110 6.4.1, 8.6: these never carry content, nor a Content-Length.
  const bool bodiless = (status >= 100 && status < 200) || status == 204 || status == 304;
  if (bodiless && body_size > 0) {
    throw std::invalid_argument("a " + std::to_string(status) + " answer cannot have a body");
  }
  out.clear();
  out.append(version == 10 ? "HTTP/1.0 " : "HTTP/1.1 ");
  append_number(out, status);
  out.push_back(' ');
  const auto reason =
      boost::beast::http::obsolete_reason(static_cast<boost::beast::http::status>(status));
  out.append(reason.data(), reason.size()).append("\r\n");
  out.append("Server: porthos\r\n");
  if (!response.content_type.empty()) append_field(out, "Content-Type", response.content_type);
  out.append("X-Content-Type-Options: nosniff\r\n");
  std::string_view connection;  // a route's own token: an Upgrade hint (426)
  for (const auto& [name, value] : response.headers) {
    if (same_name(name, "Content-Length") || same_name(name, "Transfer-Encoding") ||
        same_name(name, "Server") || same_name(name, "Content-Type") ||
        same_name(name, "X-Content-Type-Options")) {
      throw std::invalid_argument("response header " + name + " is the writer's to set");
    }
    if (same_name(name, "Connection")) {
      // Persistence is the session's (keep_alive); a route may only hint at an upgrade.
      if (!connection.empty() || !same_name(value, "Upgrade")) {
        throw std::invalid_argument("response header Connection: " + value +
                                    " (only one 'Upgrade' is a route's to set)");
      }
      connection = value;
      continue;
    }
    append_field(out, name, value);
  }
  if (!bodiless) {
    out.append("Content-Length: ");
    append_number(out, body_size);
    out.append("\r\n");
  }
  // HTTP/1.1 keeps a connection open unless told "close"; HTTP/1.0 closes it unless told
  // "keep-alive" (RFC 9112 9.3).
  const std::string_view persistence =
      version == 10 ? (keep_alive ? "keep-alive" : "") : (keep_alive ? "" : "close");
  if (!connection.empty() && !persistence.empty()) {
    append_field(out, "Connection", std::string(connection) + ", " + std::string(persistence));
  } else if (!connection.empty() || !persistence.empty()) {
    append_field(out, "Connection", connection.empty() ? persistence : connection);
  }
  out.append("\r\n");
}

}  // namespace porthos::http
