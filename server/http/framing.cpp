#include "http/framing.hpp"

#include <algorithm>
#include <cctype>
#include <string>

namespace porthos::http {

namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

Error malformed(const std::string& what) { return Error(ErrorCode::malformed_http, what); }

bool is_token_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) ||
         std::string_view("!#$%&'*+-.^_`|~").find(c) != std::string_view::npos;
}

// "METHOD SP target SP HTTP/1.x": anything else is not HTTP, whatever the headers say.
bool is_request_line(std::string_view line) {
  const auto first_space = line.find(' ');
  const auto last_space = line.rfind(' ');
  if (first_space == 0 || first_space == std::string_view::npos || last_space == first_space) {
    return false;
  }
  const auto method = line.substr(0, first_space);
  const auto target = line.substr(first_space + 1, last_space - first_space - 1);
  const auto version = line.substr(last_space + 1);
  return std::all_of(method.begin(), method.end(), is_token_char) && !target.empty() &&
         target.find(' ') == std::string_view::npos &&
         (version == "HTTP/1.1" || version == "HTTP/1.0");
}

}  // namespace

std::optional<Error> check_framing(std::string_view block) {
  int content_lengths = 0;
  int transfer_encodings = 0;
  int hosts = 0;
  std::string transfer_encoding;
  bool first = true;
  while (!block.empty()) {
    const auto end = block.find("\r\n");
    const std::string_view line = block.substr(0, end);
    block = end == std::string_view::npos ? std::string_view{} : block.substr(end + 2);
    if (first) {  // the request line
      first = false;
      if (!is_request_line(line)) return malformed("not an HTTP/1.x request line");
      continue;
    }
    if (line.empty()) break;  // the blank line ends the block
    if (line.front() == ' ' || line.front() == '\t') {
      return malformed("obsolete line folding in a header field");
    }
    const auto colon = line.find(':');
    if (colon == std::string_view::npos) return malformed("a header line without ':'");
    const std::string name = lower(line.substr(0, colon));
    const std::string_view value = trim(line.substr(colon + 1));
    if (name == "content-length") {
      ++content_lengths;
      if (value.empty() ||
          !std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        return malformed("Content-Length must be one decimal number");
      }
    } else if (name == "transfer-encoding") {
      ++transfer_encodings;
      transfer_encoding = lower(value);
    } else if (name == "host") {
      ++hosts;
    }
  }
  if (content_lengths > 1) return malformed("Content-Length is given more than once");
  if (transfer_encodings > 1 || (transfer_encodings == 1 && transfer_encoding != "chunked")) {
    return malformed("Transfer-Encoding must be exactly 'chunked'");
  }
  if (transfer_encodings > 0 && content_lengths > 0) {
    return malformed("a request has Content-Length or Transfer-Encoding, not both");
  }
  if (hosts == 0) return Error(ErrorCode::missing_host, "the request has no Host header");
  if (hosts > 1) return Error(ErrorCode::bad_host, "the request has more than one Host header");
  return std::nullopt;
}

}  // namespace porthos::http
