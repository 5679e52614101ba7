#pragma once
// An answer's status line and header fields, written by hand into a reused buffer. Beast's
// serializer and its four nested write operations cost a third of a /v1/state request's
// instructions (callgrind, docs/BENCHMARKS.md); the head is a dozen fields, and Beast still
// parses every request.

#include <cstddef>
#include <string>

#include "http/message.hpp"

namespace porthos::http {

// Replaces `out` with the head of `response`, whose body is `body_size` bytes long, for a
// request of HTTP `version` (10 or 11): Server, Content-Type (when set), nosniff, the route's
// fields, Content-Length (not on 1xx, 204 and 304) and the Connection tokens keep-alive needs.
// Throws std::invalid_argument for a field that could split the head (a control character in
// it, a name that is not a token), a field the writer owns (Content-Length, Transfer-Encoding,
// Server, Content-Type, X-Content-Type-Options; Connection other than one "Upgrade" hint) or a
// body on a status that must not have one.
void write_response_head(std::string& out, const Response& response, std::size_t body_size,
                         unsigned version, bool keep_alive);

}  // namespace porthos::http
