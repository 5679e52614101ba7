#pragma once
// A value or the Error that prevented it: what a command answers across threads (the simulation
// thread, planning workers), where an exception cannot travel.

#include <utility>
#include <variant>

#include "porthos/common/error.hpp"

namespace porthos {

// The value of an operation that has nothing to report but success.
struct Done {};

template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : value_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return std::holds_alternative<T>(value_); }
  explicit operator bool() const { return ok(); }
  const T& value() const& { return std::get<T>(value_); }
  T& value() & { return std::get<T>(value_); }
  T&& value() && { return std::get<T>(std::move(value_)); }
  const Error& error() const { return std::get<Error>(value_); }

 private:
  std::variant<T, Error> value_;
};

}  // namespace porthos
