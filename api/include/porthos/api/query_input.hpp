#pragma once
// Strict reading of URL query parameters, the counterpart of ObjectReader for GET requests:
// malformed values are 400s naming the parameter, unknown parameters are refused by finish().

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>

namespace porthos::api {

// `text` as a finite number, or a 400 naming parameter `name`.
double parse_query_number(const std::string& text, const std::string& name);

class QueryReader {
 public:
  explicit QueryReader(const std::map<std::string, std::string>& query) : query_(query) {}

  std::optional<std::string> string(const std::string& key);
  std::optional<std::int64_t> integer(const std::string& key);
  std::optional<double> number(const std::string& key);
  std::optional<bool> boolean(const std::string& key);  // true|false|1|0

  void finish() const;

 private:
  const std::string* find(const std::string& key);

  const std::map<std::string, std::string>& query_;
  std::set<std::string> read_;
};

}  // namespace porthos::api
