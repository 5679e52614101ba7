// The HTTP layer's checks of a raw request: header framing, then routing and the access policy
// on what the framing let through.

#include "fuzz_support.hpp"
#include "http/access_policy.hpp"
#include "http/framing.hpp"
#include "http/router.hpp"

using namespace porthos;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto raw = fuzz::text(data, size);
  fuzz::expect_only_errors([&] {
    if (auto error = http::check_framing(raw)) api::error_body(*error);
  });
  static const http::Router router = [] {
    http::Router r;
    const auto ok = [](const http::Request&, const http::Responder& respond) {
      respond(http::Response::json({{"ok", true}}));
    };
    r.add(http::Method::get, "/v1/jobs/{id}", ok);
    r.add(http::Method::del, "/v1/jobs/{id}", ok);
    r.add(http::Method::post, "/v1/plan", ok);
    r.add(http::Method::post, "/v1/scene/import", ok, {8 << 20, "text/plain"});
    r.add(http::Method::get, "/v1/fail", [](const http::Request&, const http::Responder&) {
      throw std::runtime_error("handler failure");
    });
    return r;
  }();
  // The first line is the target, the rest header lines "name: value".
  const auto newline = raw.find('\n');
  http::Request request;
  request.method = size > 0 ? static_cast<http::Method>(data[0] % 6) : http::Method::get;
  try {
    http::parse_target(raw.substr(0, newline), request);
  } catch (const Error&) {
    return 0;
  }
  std::string_view rest = newline == std::string_view::npos ? "" : raw.substr(newline + 1);
  while (!rest.empty()) {
    const auto end = rest.find('\n');
    const auto line = rest.substr(0, end);
    rest = end == std::string_view::npos ? "" : rest.substr(end + 1);
    const auto colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    request.headers.emplace_back(std::string(line.substr(0, colon)),
                                 std::string(line.substr(colon + 1)));
  }
  http::AccessPolicy policy;
  policy.token = "token";
  policy.hosts = http::default_hosts("127.0.0.1", 8080, {"robot.lab"});
  if (auto error = http::check_access(policy, request, false, true)) api::error_body(*error);
  int answers = 0;
  router.dispatch(request, [&](http::Response response) {
    ++answers;
    if (response.status < 100 || response.status > 599) std::abort();
  });
  if (answers != 1) std::abort();  // every request answered exactly once
  return 0;
}
