#pragma once
// Shared by the fuzz targets: what may escape a parser (porthos::Error, always with an error body
// that renders) and what is a finding (any other exception, a crash, a sanitizer report).

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "porthos/api/error.hpp"

namespace porthos::fuzz {

// Runs `parse`; an Error is the expected refusal (its body must render as JSON), anything else
// aborts so libFuzzer records the input.
template <class Parse>
void expect_only_errors(Parse parse) {
  try {
    parse();
  } catch (const Error& error) {
    const std::string body = api::error_body(error);
    if (body.empty() || body.front() != '{') std::abort();
  } catch (const std::exception& other) {
    std::fprintf(stderr, "unexpected exception: %s\n", other.what());
    std::abort();
  }
}

inline std::string_view text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace porthos::fuzz
