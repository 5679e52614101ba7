#pragma once
// How errors reach clients: every failure a client can see is a porthos::Error, rendered as
// {"error":{"code":"...","message":"..."}} with the HTTP status of its code's kind. This is the
// only place where error kinds become HTTP statuses.

#include <string>

#include "porthos/common/error.hpp"

namespace porthos::api {

using porthos::Error;
using porthos::ErrorCode;

int http_status(ErrorKind kind);
inline int http_status(const Error& error) { return http_status(error.kind()); }

// The error's JSON body. Bytes of the message that are not UTF-8 are replaced (U+FFFD), so an
// error about a client's bad bytes can always be sent.
std::string error_body(const Error& error);

}  // namespace porthos::api
