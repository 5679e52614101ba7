#pragma once
// The API's error model: every failure a client can see is an ApiError, rendered as
// {"error":{"code":"...","message":"..."}} with its HTTP status.

#include <stdexcept>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace porthos::api {

class ApiError : public std::runtime_error {
 public:
  ApiError(int status, std::string code, const std::string& message)
      : std::runtime_error(message), status_(status), code_(std::move(code)) {}

  int status() const { return status_; }
  const std::string& code() const { return code_; }
  nlohmann::json to_json() const;

 private:
  int status_;
  std::string code_;
};

// One constructor per status the API uses, so call sites read as the contract does.
ApiError bad_request(const std::string& message, std::string code = "bad_request");
ApiError not_found(const std::string& message, std::string code = "not_found");
ApiError conflict(const std::string& message, std::string code = "conflict");
ApiError unprocessable(const std::string& message, std::string code = "unprocessable");
ApiError too_many_requests(const std::string& message, std::string code = "queue_full");
ApiError internal_error(const std::string& message, std::string code = "internal");
ApiError unavailable(const std::string& message, std::string code = "unavailable");

}  // namespace porthos::api
