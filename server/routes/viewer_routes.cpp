// GET / (the live page, viewer/index.html), its scripts (/viewer.js, /scene3d.js) and three.js
// (/vendor/..., viewer/node_modules), compiled into the binary like the spec. Public: a browser
// cannot send the bearer token when it opens a page, and the files hold no data (the page takes the
// token as #token=... and sends it on its own requests).

#include <string_view>
#include <utility>

#include "routes/routes.hpp"

namespace porthos {
namespace embedded {
extern const std::string_view viewer_index_html;
extern const std::string_view viewer_js;
extern const std::string_view viewer_scene3d_js;
extern const std::string_view three_module_js;
extern const std::string_view three_core_js;
extern const std::string_view orbit_controls_js;
}  // namespace embedded

namespace routes {

namespace {

// `cache`: the Cache-Control value (the page revalidates; three.js changes only with a new build).
http::Handler serve(std::string_view body, std::string_view content_type,
                    std::string_view cache = "no-cache") {
  return [body, type = std::string(content_type), cache = std::string(cache)](
             const http::Request&, const http::Responder& respond) {
    auto response = http::Response::bytes(std::string(body), type);
    response.headers.emplace_back("Cache-Control", cache);
    respond(std::move(response));
  };
}

}  // namespace

void add_viewer_routes(http::Router& router, Context&) {
  http::RouteOptions options;
  options.public_route = true;
  router.add(http::Method::get, "/", serve(embedded::viewer_index_html, "text/html; charset=utf-8"),
             options);
  const std::pair<const char*, std::string_view> scripts[] = {
      {"/viewer.js", embedded::viewer_js},
      {"/scene3d.js", embedded::viewer_scene3d_js},
      {"/vendor/three.module.js", embedded::three_module_js},
      {"/vendor/three.core.js", embedded::three_core_js},
      {"/vendor/OrbitControls.js", embedded::orbit_controls_js},
  };
  for (const auto& [path, body] : scripts) {
    const bool vendor = std::string_view(path).starts_with("/vendor/");
    router.add(http::Method::get, path,
               serve(body, "text/javascript; charset=utf-8",
                     vendor ? "public, max-age=86400" : "no-cache"),
               options);
  }
}

}  // namespace routes
}  // namespace porthos
