#include "porthos/common/error.hpp"

#include <array>

namespace porthos {

namespace {

struct CodeInfo {
  ErrorCode code;
  std::string_view name;
  ErrorKind kind;
};

constexpr std::array kCodes = {
#define PORTHOS_ERROR_INFO(code, kind) CodeInfo{ErrorCode::code, #code, ErrorKind::kind},
    PORTHOS_ERROR_CODES(PORTHOS_ERROR_INFO)
#undef PORTHOS_ERROR_INFO
};

constexpr std::array kAllCodes = [] {
  std::array<ErrorCode, kCodes.size()> out{};
  for (std::size_t i = 0; i < kCodes.size(); ++i) out[i] = kCodes[i].code;
  return out;
}();

}  // namespace

std::string_view to_string(ErrorCode code) { return kCodes[static_cast<std::size_t>(code)].name; }

ErrorKind kind_of(ErrorCode code) { return kCodes[static_cast<std::size_t>(code)].kind; }

std::optional<ErrorCode> error_code_from_string(std::string_view text) {
  for (const auto& info : kCodes) {
    if (info.name == text) return info.code;
  }
  return std::nullopt;
}

std::span<const ErrorCode> all_error_codes() { return kAllCodes; }

}  // namespace porthos
