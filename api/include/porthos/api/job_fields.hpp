#pragma once
// ?fields=... on job answers (GET /v1/jobs/{id}, POST /v1/plan): comma-separated dotted paths to
// keep ("result.path_length"), or, with a leading '-', to leave out
// ("-result.trajectory,-request"). id, kind, group, status and created_at always come. Parsed (and
// refused with 400: an empty name, or not a job field) before any work; leave the parameter out
// for the whole job.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace porthos::api {

struct FieldSelection {
  std::vector<std::vector<std::string>> keep, drop;
};

FieldSelection parse_fields(const std::string& fields);
// `job` (a Job document of the spec) cut down to `selection`.
nlohmann::json select_fields(const nlohmann::json& job, const FieldSelection& selection);

}  // namespace porthos::api
