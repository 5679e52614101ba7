#include "porthos/api/error.hpp"

#include <nlohmann/json.hpp>

namespace porthos::api {

nlohmann::json ApiError::to_json() const {
  return {{"error", {{"code", code_}, {"message", what()}}}};
}

ApiError bad_request(const std::string& message, std::string code) {
  return {400, std::move(code), message};
}
ApiError not_found(const std::string& message, std::string code) {
  return {404, std::move(code), message};
}
ApiError conflict(const std::string& message, std::string code) {
  return {409, std::move(code), message};
}
ApiError unprocessable(const std::string& message, std::string code) {
  return {422, std::move(code), message};
}
ApiError too_many_requests(const std::string& message, std::string code) {
  return {429, std::move(code), message};
}
ApiError internal_error(const std::string& message, std::string code) {
  return {500, std::move(code), message};
}
ApiError unavailable(const std::string& message, std::string code) {
  return {503, std::move(code), message};
}

}  // namespace porthos::api
