#include "porthos/api/json_input.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include "porthos/api/error.hpp"

namespace porthos::api {

namespace {

const char* type_name(const Json& value) { return value.type_name(); }

Error wrong_type(const std::string& field, const char* expected, const Json& value) {
  return Error(ErrorCode::invalid_type,
               "field '" + field + "' must be " + expected + ", got " + type_name(value));
}

// What people write for a field, and the field it usually is.
constexpr std::pair<std::string_view, std::string_view> kSynonyms[] = {
    {"time", "duration"},
    {"seconds", "duration"},
    {"speed", "v"},
    {"velocity", "v"},
    {"linear", "v"},
    {"angular", "omega"},
    {"angular_velocity", "omega"},
    {"yaw_rate", "omega"},
    {"rotation", "orientation"},
    {"quaternion", "orientation"},
    {"quat", "orientation"},
    {"target", "goal"},
    {"pos", "position"},
    {"location", "position"},
    {"name", "object"},
    {"id", "plan"},
    {"grip_force", "force"},
    {"width", "opening"},
};

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The field `key` was probably meant to be, among those asked for.
std::optional<std::string> meant(std::string_view key,
                                 const std::set<std::string, std::less<>>& asked) {
  for (const auto& [said, field] : kSynonyms) {
    if (said == key && asked.count(field)) return std::string(field);
  }
  std::optional<std::string> best;
  // A typo: at most one edit in three characters (none for one- or two-letter keys).
  std::size_t best_distance = (key.size() + 1) / 3 + 1;
  for (const auto& candidate : asked) {
    const std::size_t d = edit_distance(key, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  return best;
}

}  // namespace

Json parse_object(std::string_view body) {
  if (body.find_first_not_of(" \t\r\n") == std::string_view::npos) return Json::object();
  // nlohmann's lexer reads a NUL byte as the end of its input: what follows would be ignored.
  if (body.find('\0') != std::string_view::npos) {
    throw Error(ErrorCode::malformed_json, "malformed JSON: the body holds a NUL byte");
  }
  Json parsed;
  try {
    parsed = Json::parse(body);
  } catch (const Json::parse_error& e) {
    throw Error(ErrorCode::malformed_json, std::string("malformed JSON: ") + e.what());
  } catch (const Json::out_of_range& e) {
    // nlohmann refuses numbers beyond double range (1e999) while parsing.
    throw Error(ErrorCode::invalid_number, std::string("number out of range: ") + e.what());
  }
  if (!parsed.is_object()) {
    throw Error(ErrorCode::invalid_type,
                std::string("request body must be a JSON object, got ") + type_name(parsed));
  }
  return parsed;
}

void require_positive(double value, const std::string& field, double max, const std::string& unit) {
  if (value > 0.0 && value <= max) return;
  std::ostringstream range;
  range << field << " must be ";
  if (std::isinf(max)) {
    range << "> 0";
  } else {
    range << "in (0, " << max << "]";
  }
  if (!unit.empty()) range << " " << unit;
  throw Error(ErrorCode::out_of_range, range.str());
}

std::array<double, 4> unit_quaternion(const Json& value, const std::string& field) {
  auto q = numbers<4>(value, field);
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (norm < 1e-6) throw Error(ErrorCode::invalid_value, field + " must be a non-zero quaternion");
  for (double& x : q) x /= norm;
  return q;
}

double finite_number(const Json& value, const std::string& field) {
  if (!value.is_number()) throw wrong_type(field, "a number", value);
  const double x = value.get<double>();
  if (!std::isfinite(x)) {
    throw Error(ErrorCode::invalid_number, "field '" + field + "' must be a finite number");
  }
  return x;
}

ObjectReader::ObjectReader(const Json& object, std::string path)
    : object_(object), path_(std::move(path)) {
  if (!object_.is_object()) {
    throw wrong_type(path_.empty() ? std::string("body") : path_, "an object", object_);
  }
}

std::string ObjectReader::field(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool ObjectReader::has(std::string_view key) const {
  return object_.find(std::string(key)) != object_.end();
}

const Json* ObjectReader::find(std::string_view key) {
  asked_.emplace(key);
  auto it = object_.find(std::string(key));
  if (it == object_.end()) return nullptr;
  read_.emplace(key);
  return &*it;
}

const Json& ObjectReader::require(std::string_view key) {
  const Json* value = find(key);
  if (value == nullptr) {
    throw Error(ErrorCode::missing_field, "missing required field '" + field(key) + "'");
  }
  return *value;
}

double ObjectReader::number(std::string_view key) {
  return finite_number(require(key), field(key));
}

std::optional<double> ObjectReader::optional_number(std::string_view key) {
  const Json* value = find(key);
  if (value == nullptr) return std::nullopt;
  return finite_number(*value, field(key));
}

std::int64_t ObjectReader::integer(std::string_view key) {
  const Json& value = require(key);
  const double x = finite_number(value, field(key));
  if (value.is_number_integer()) return value.get<std::int64_t>();
  if (std::floor(x) != x || std::abs(x) > 9.0e15) {
    throw Error(ErrorCode::invalid_type, "field '" + field(key) + "' must be an integer");
  }
  return static_cast<std::int64_t>(x);
}

std::optional<std::int64_t> ObjectReader::optional_integer(std::string_view key) {
  if (!has(key)) return std::nullopt;
  return integer(key);
}

bool ObjectReader::boolean(std::string_view key) {
  const Json& value = require(key);
  if (!value.is_boolean()) throw wrong_type(field(key), "a boolean", value);
  return value.get<bool>();
}

std::optional<bool> ObjectReader::optional_boolean(std::string_view key) {
  if (!has(key)) return std::nullopt;
  return boolean(key);
}

std::string ObjectReader::string(std::string_view key) {
  const Json& value = require(key);
  if (!value.is_string()) throw wrong_type(field(key), "a string", value);
  return value.get<std::string>();
}

std::optional<std::string> ObjectReader::optional_string(std::string_view key) {
  if (!has(key)) return std::nullopt;
  return string(key);
}

const Json& ObjectReader::object(std::string_view key) {
  const Json& value = require(key);
  if (!value.is_object()) throw wrong_type(field(key), "an object", value);
  return value;
}

const Json* ObjectReader::optional_object(std::string_view key) {
  if (!has(key)) return nullptr;
  return &object(key);
}

const Json& ObjectReader::array(std::string_view key) {
  const Json& value = require(key);
  if (!value.is_array()) throw wrong_type(field(key), "an array", value);
  return value;
}

const Json* ObjectReader::optional_array(std::string_view key) {
  if (!has(key)) return nullptr;
  return &array(key);
}

const Json* ObjectReader::optional_value(std::string_view key) { return find(key); }

namespace {

double checked_angle(double value, const std::string& field) {
  constexpr double kTurn = 6.283185307179586;
  if (std::abs(value) <= kTurn + 1e-9) return value;
  std::ostringstream message;
  message << field << " = " << value << " is more than a turn: angles are in radians";
  if (std::abs(value) <= 360.0) {
    message << " (" << value << " degrees would be " << value * kTurn / 360.0 << " rad)";
  }
  throw Error(ErrorCode::out_of_range, message.str());
}

}  // namespace

double ObjectReader::angle(std::string_view key) { return checked_angle(number(key), field(key)); }

std::optional<double> ObjectReader::optional_angle(std::string_view key) {
  const auto value = optional_number(key);
  if (!value) return std::nullopt;
  return checked_angle(*value, field(key));
}

void ObjectReader::finish() const {
  for (const auto& [key, value] : object_.items()) {
    if (read_.find(key) == read_.end()) {
      std::string message = "unknown field '" + field(key) + "'";
      if (const auto fix = meant(key, asked_)) message += ": did you mean '" + *fix + "'?";
      if (!asked_.empty()) {
        message += " (" + (path_.empty() ? std::string("the body") : path_) + " takes:";
        for (const auto& name : asked_) message += " " + name;
        message += ")";
      }
      throw Error(ErrorCode::unknown_field, message);
    }
  }
}

}  // namespace porthos::api
