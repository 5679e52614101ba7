// Request targets (path and query), the query parsers of the GET routes, and job projections
// (?fields=) applied to a job document.

#include "fuzz_support.hpp"
#include "http/message.hpp"
#include "porthos/api/job_fields.hpp"
#include "porthos/api/perception_requests.hpp"
#include "porthos/api/query_input.hpp"

using namespace porthos;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::expect_only_errors([&] {
    http::Request request;
    http::parse_target(fuzz::text(data, size), request);
    // What parse_target lets through is clean UTF-8, so every message built from it renders.
    if (!http::is_clean_utf8(request.path)) std::abort();
    for (const auto& [key, value] : request.query) {
      if (!http::is_clean_utf8(key) || !http::is_clean_utf8(value)) std::abort();
    }
    fuzz::expect_only_errors([&] { api::parse_render_query(request.query); });
    fuzz::expect_only_errors([&] { api::parse_pointcloud_query(request.query); });
    if (const auto fields = request.query.find("fields"); fields != request.query.end()) {
      fuzz::expect_only_errors([&] {
        const auto selection = api::parse_fields(fields->second);
        const nlohmann::json job = {
            {"id", "job-1"},
            {"kind", "plan"},
            {"group", "arm"},
            {"status", "failed"},
            {"created_at", 1.0},
            {"progress", {{"fraction", 0.5}}},
            {"request", {{"goal", {{"joints", {{"wrist_roll", 0.1}}}}}}},
            {"result", {{"path", nlohmann::json::array({{0.0, 1.0}})}, {"trajectory", 7}}}};
        const auto cut = api::select_fields(job, selection);
        // The job's identity always comes.
        for (const char* key : {"id", "kind", "group", "status", "created_at"}) {
          if (!cut.contains(key)) std::abort();
        }
      });
    }
    fuzz::expect_only_errors([&] {
      api::QueryReader in(request.query);
      in.integer("offset");
      in.number("distance");
      in.boolean("realism");
      in.finish();
    });
  });
  return 0;
}
