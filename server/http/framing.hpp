#pragma once
// Checks of a request's raw header block (request line to the blank line) for framing that two
// HTTP parsers could read differently: the requests a proxy and this server would split in
// different places (request smuggling). Beast alone treats `Transfer-Encoding: gzip` or
// `chunked, identity` as "no body" and reads the body as the next request.

#include <optional>
#include <string_view>

#include "porthos/common/error.hpp"

namespace porthos::http {

// nullopt when the block is acceptable; otherwise Error malformed_http (obsolete line folding,
// Transfer-Encoding other than exactly "chunked", a Content-Length repeated, listed or not a
// number, both), missing_host or bad_host (no Host, or several).
std::optional<Error> check_framing(std::string_view header_block);

}  // namespace porthos::http
