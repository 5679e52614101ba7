#pragma once
// Strict reading of JSON request bodies: wrong types, non-finite numbers, missing or unknown fields
// become 400 errors that name the offending field.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "porthos/common/error.hpp"
#include "porthos/common/names.hpp"

namespace porthos::api {

using Json = nlohmann::json;

// Parses a body that must hold one JSON object (an empty body reads as {}).
Json parse_object(std::string_view body);

// Reads one JSON object field by field. finish() rejects the fields nobody asked for, so a typo
// ("omgea") is an error rather than a silently ignored value.
class ObjectReader {
 public:
  explicit ObjectReader(const Json& object, std::string path = "");

  bool has(std::string_view key) const;

  double number(std::string_view key);
  std::optional<double> optional_number(std::string_view key);
  std::int64_t integer(std::string_view key);
  std::optional<std::int64_t> optional_integer(std::string_view key);
  bool boolean(std::string_view key);
  std::optional<bool> optional_boolean(std::string_view key);
  std::string string(std::string_view key);
  std::optional<std::string> optional_string(std::string_view key);
  const Json& object(std::string_view key);
  const Json* optional_object(std::string_view key);
  const Json& array(std::string_view key);
  const Json* optional_array(std::string_view key);
  // An angle in radians within a turn either way; a value past it (a degree given by mistake)
  // is Error out_of_range saying so.
  double angle(std::string_view key);
  std::optional<double> optional_angle(std::string_view key);
  // A name of enum E (porthos/common/names.hpp); `code` (invalid_value by default) with the
  // valid names when it is none of them.
  template <class E>
  std::optional<E> optional_enum(std::string_view key, ErrorCode code = ErrorCode::invalid_value) {
    const auto text = optional_string(key);
    if (!text) return std::nullopt;
    if (const auto value = parse_name<E>(*text)) return value;
    throw Error(code, field(key) + " must be " + name_choices<E>() + ", got '" + *text + "'");
  }
  // Any JSON value (for fields that accept several types); marks the field as read.
  const Json* optional_value(std::string_view key);

  // Name of a field for messages: "goal.pose.position".
  std::string field(std::string_view key) const;

  // 400 unknown_field for a key nothing read, with the fix when there is an obvious one ("did you
  // mean 'duration'": a near spelling or a common synonym of a field asked for) and the fields
  // this object takes.
  void finish() const;

 private:
  const Json& require(std::string_view key);
  const Json* find(std::string_view key);

  const Json& object_;
  std::string path_;
  std::set<std::string, std::less<>> read_;
  std::set<std::string, std::less<>> asked_;  // every key looked for, given or not
};

// A JSON value as a finite double, or a 400 naming `field`.
double finite_number(const Json& value, const std::string& field);

// An array of exactly N finite numbers, or a 400 naming `field`.
template <std::size_t N>
std::array<double, N> numbers(const Json& value, const std::string& field) {
  if (!value.is_array() || value.size() != N) {
    throw Error(ErrorCode::invalid_type,
                "field '" + field + "' must be an array of " + std::to_string(N) + " numbers");
  }
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = finite_number(value[i], field);
  return out;
}

// A quaternion [x, y, z, w] normalised; 400 for a wrong shape, 422 for a zero one.
std::array<double, 4> unit_quaternion(const Json& value, const std::string& field);

// Error out_of_range naming `field` (and `unit`) unless 0 < value <= max.
void require_positive(double value, const std::string& field,
                      double max = std::numeric_limits<double>::infinity(),
                      const std::string& unit = "");

}  // namespace porthos::api
