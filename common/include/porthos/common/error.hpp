#pragma once
// The project's one list of error codes (MoveIt-style: one enum, one string form each) and the
// error type every layer throws. A code belongs to a kind (what went wrong, in the caller's terms);
// only the API layer turns a kind into an HTTP status (porthos/api/error.hpp).

#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace porthos {

enum class ErrorKind {
  invalid_input,       // the request is malformed (types, syntax, unknown fields)
  unauthorized,        // no or wrong credentials
  forbidden,           // refused whoever asks (a foreign origin)
  not_found,           // no such route or resource
  method_not_allowed,  // the resource exists, not with this method
  conflict,            // valid, but not in the current state
  too_large,           // the body is over the route's limit
  unsupported_media,   // the body's content type is not accepted
  unprocessable,       // well-formed, but out of limits, unknown names, unreachable
  too_many_requests,   // a bounded queue is full: retry later
  headers_too_large,   // the request's headers are over the limit
  upgrade_required,    // a WebSocket route asked without the upgrade
  internal,            // a bug
  unavailable,         // the service cannot answer now (stopping, rendering down)
};

// X(code, kind): the codes a client can see, by kind.
#define PORTHOS_ERROR_CODES(X)                 \
  X(bad_request, invalid_input)                \
  X(malformed_http, invalid_input)             \
  X(malformed_json, invalid_input)             \
  X(malformed_scene, invalid_input)            \
  X(malformed_urdf, invalid_input)             \
  X(invalid_type, invalid_input)               \
  X(invalid_number, invalid_input)             \
  X(invalid_request, invalid_input)            \
  X(missing_field, invalid_input)              \
  X(unknown_field, invalid_input)              \
  X(unknown_parameter, invalid_input)          \
  X(missing_host, invalid_input)               \
  X(bad_host, invalid_input)                   \
  X(unauthorized, unauthorized)                \
  X(forbidden_origin, forbidden)               \
  X(not_found, not_found)                      \
  X(unknown_route, not_found)                  \
  X(unknown_job, not_found)                    \
  X(unknown_plan, not_found)                   \
  X(unknown_object, not_found)                 \
  X(no_trace, not_found)                       \
  X(method_not_allowed, method_not_allowed)    \
  X(conflict, conflict)                        \
  X(arm_busy, conflict)                        \
  X(base_busy, conflict)                       \
  X(gripper_busy, conflict)                    \
  X(not_paused, conflict)                      \
  X(attached, conflict)                        \
  X(not_attached, conflict)                    \
  X(not_between_fingers, conflict)             \
  X(holding, conflict)                         \
  X(name_taken, conflict)                      \
  X(job_finished, conflict)                    \
  X(plan_not_ready, conflict)                  \
  X(plan_stale, conflict)                      \
  X(start_mismatch, conflict)                  \
  X(overlaps_robot, conflict)                  \
  X(payload_too_large, too_large)              \
  X(unsupported_media_type, unsupported_media) \
  X(unprocessable, unprocessable)              \
  X(out_of_range, unprocessable)               \
  X(invalid_value, unprocessable)              \
  X(invalid_goal, unprocessable)               \
  X(invalid_name, unprocessable)               \
  X(invalid_scene, unprocessable)              \
  X(invalid_bounds, unprocessable)             \
  X(invalid_parameter, unprocessable)          \
  X(empty, unprocessable)                      \
  X(wrong_group, unprocessable)                \
  X(unknown_joint, unprocessable)              \
  X(unknown_group, unprocessable)              \
  X(unknown_link, unprocessable)               \
  X(unknown_camera, unprocessable)             \
  X(unknown_controller, unprocessable)         \
  X(unknown_keyframe, unprocessable)           \
  X(unknown_planner, unprocessable)            \
  X(unknown_scene, unprocessable)              \
  X(unsupported_planner, unprocessable)        \
  X(not_attachable, unprocessable)             \
  X(not_graspable, unprocessable)              \
  X(not_removable, unprocessable)              \
  X(plan_failed, unprocessable)                \
  X(start_in_collision, unprocessable)         \
  X(start_within_padding, unprocessable)       \
  X(start_out_of_bounds, unprocessable)        \
  X(start_out_of_limits, unprocessable)        \
  X(start_violates_constraint, unprocessable)  \
  X(goal_in_collision, unprocessable)          \
  X(goal_out_of_bounds, unprocessable)         \
  X(goal_unreachable, unprocessable)           \
  X(goal_violates_constraint, unprocessable)   \
  X(place_unsupported, unprocessable)          \
  X(queue_full, too_many_requests)             \
  X(render_busy, too_many_requests)            \
  X(too_many_connections, too_many_requests)   \
  X(headers_too_large, headers_too_large)      \
  X(upgrade_required, upgrade_required)        \
  X(internal, internal)                        \
  X(unavailable, unavailable)                  \
  X(render_unavailable, unavailable)           \
  X(render_failed, unavailable)                \
  X(octomap_failed, unavailable)               \
  X(overloaded, unavailable)

enum class ErrorCode {
#define PORTHOS_ERROR_ENUM(code, kind) code,
  PORTHOS_ERROR_CODES(PORTHOS_ERROR_ENUM)
#undef PORTHOS_ERROR_ENUM
};

std::string_view to_string(ErrorCode code);
ErrorKind kind_of(ErrorCode code);
std::optional<ErrorCode> error_code_from_string(std::string_view text);
// Every code, in declaration order.
std::span<const ErrorCode> all_error_codes();

// The error every layer throws: a code and a message for people. Constructed (code, message)
// everywhere.
class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}

  ErrorCode code() const { return code_; }
  ErrorKind kind() const { return kind_of(code_); }

 private:
  ErrorCode code_;
};

}  // namespace porthos
