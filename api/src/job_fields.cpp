#include "porthos/api/job_fields.hpp"

#include <algorithm>
#include <array>
#include <string_view>

#include "porthos/common/error.hpp"

namespace porthos::api {

using nlohmann::json;

namespace {

// Every part, empty ones too ("a,,b" has three; "" has one).
std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts(1);
  for (const char c : text) {
    if (c == separator) {
      parts.emplace_back();
    } else {
      parts.back().push_back(c);
    }
  }
  return parts;
}

// The Job schema's top-level fields; the first five always come.
constexpr std::array<std::string_view, 11> kJobFields = {
    "id",          "kind",  "group",    "status",  "created_at", "started_at",
    "finished_at", "error", "progress", "request", "result"};
constexpr std::size_t kAlwaysSent = 5;

void check_job_field(const std::string& name) {
  if (std::find(kJobFields.begin(), kJobFields.end(), name) != kJobFields.end()) return;
  std::string message = "a job has no field '" + name + "' (fields: ";
  for (const auto field : kJobFields) message += std::string(field) + " ";
  message.back() = ')';
  throw Error(ErrorCode::unknown_field, message);
}

// Copies `path` of `from` into `to`, when `from` has it (a finished plan has a result, a queued
// one does not).
void keep_path(const json& from, const std::vector<std::string>& path, json& to) {
  const json* source = &from;
  json* target = &to;
  for (std::size_t k = 0; k < path.size(); ++k) {
    if (!source->is_object() || !source->contains(path[k])) return;
    source = &(*source)[path[k]];
    if (k + 1 == path.size()) {
      (*target)[path[k]] = *source;
    } else {
      if (!target->contains(path[k]) || !(*target)[path[k]].is_object()) {
        (*target)[path[k]] = json::object();
      }
      target = &(*target)[path[k]];
    }
  }
}

void drop_path(json& doc, const std::vector<std::string>& path) {
  json* at = &doc;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    if (!at->is_object() || !at->contains(path[k])) return;
    at = &(*at)[path[k]];
  }
  if (at->is_object()) at->erase(path.back());
}

}  // namespace

FieldSelection parse_fields(const std::string& fields) {
  FieldSelection selection;
  for (const auto& field : split(fields, ',')) {
    const bool leave_out = !field.empty() && field.front() == '-';
    auto path = split(leave_out ? field.substr(1) : field, '.');
    if (std::any_of(path.begin(), path.end(), [](const auto& part) { return part.empty(); })) {
      throw Error(ErrorCode::bad_request,
                  "fields='" + fields + "' has an empty field name (fields=a,b.c,-d)");
    }
    check_job_field(path.front());
    (leave_out ? selection.drop : selection.keep).push_back(std::move(path));
  }
  return selection;
}

json select_fields(const json& job, const FieldSelection& selection) {
  json out = job;
  if (!selection.keep.empty()) {
    out = json::object();
    for (std::size_t k = 0; k < kAlwaysSent; ++k) keep_path(job, {std::string(kJobFields[k])}, out);
    for (const auto& path : selection.keep) keep_path(job, path, out);
  }
  for (const auto& path : selection.drop) {
    if (path.size() == 1 && std::find(kJobFields.begin(), kJobFields.begin() + kAlwaysSent,
                                      path.front()) != kJobFields.begin() + kAlwaysSent) {
      continue;  // always sent
    }
    drop_path(out, path);
  }
  return out;
}

}  // namespace porthos::api
