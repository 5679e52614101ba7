#include "porthos/api/query_input.hpp"

#include <cmath>
#include <cstdlib>
#include <regex>

#include "porthos/api/error.hpp"

namespace porthos::api {

namespace {

// JSON's number grammar: no sign but '-', no leading zeros, no spaces, no hex or "inf".
bool is_json_number(const std::string& text, bool integer) {
  static const std::regex kNumber(R"(-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?)");
  static const std::regex kInteger(R"(-?(0|[1-9][0-9]*))");
  return std::regex_match(text, integer ? kInteger : kNumber);
}

}  // namespace

const std::string* QueryReader::find(const std::string& key) {
  const auto it = query_.find(key);
  if (it == query_.end()) return nullptr;
  read_.insert(key);
  return &it->second;
}

std::optional<std::string> QueryReader::string(const std::string& key) {
  const auto* value = find(key);
  return value ? std::optional<std::string>(*value) : std::nullopt;
}

std::optional<std::int64_t> QueryReader::integer(const std::string& key) {
  const auto* value = find(key);
  if (value == nullptr) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long long parsed = std::strtoll(value->c_str(), &end, 10);
  if (!is_json_number(*value, true) || *end != '\0' || errno == ERANGE) {
    throw Error(ErrorCode::invalid_type,
                "query parameter '" + key + "' must be an integer, got '" + *value + "'");
  }
  return parsed;
}

double parse_query_number(const std::string& text, const std::string& name) {
  char* end = nullptr;
  const double parsed = std::strtod(text.c_str(), &end);
  if (!is_json_number(text, false) || *end != '\0') {
    throw Error(ErrorCode::invalid_type,
                "query parameter '" + name + "' must be a number, got '" + text + "'");
  }
  if (!std::isfinite(parsed)) {
    throw Error(ErrorCode::invalid_number, "query parameter '" + name + "' must be finite");
  }
  return parsed;
}

std::optional<double> QueryReader::number(const std::string& key) {
  const auto* value = find(key);
  if (value == nullptr) return std::nullopt;
  return parse_query_number(*value, key);
}

std::optional<bool> QueryReader::boolean(const std::string& key) {
  const auto* value = find(key);
  if (value == nullptr) return std::nullopt;
  if (*value == "true" || *value == "1") return true;
  if (*value == "false" || *value == "0") return false;
  throw Error(ErrorCode::invalid_type,
              "query parameter '" + key + "' must be true or false, got '" + *value + "'");
}

void QueryReader::finish() const {
  for (const auto& [key, value] : query_) {
    if (read_.count(key) == 0) {
      throw Error(ErrorCode::unknown_parameter, "unknown query parameter '" + key + "'");
    }
  }
}

}  // namespace porthos::api
