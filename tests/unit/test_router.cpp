#include <gtest/gtest.h>

#include "http/router.hpp"

using namespace porthos::http;

namespace {

Response call(const Router& router, Method method, const std::string& path) {
  Request request;
  request.method = method;
  request.path = path;
  Response out;
  router.dispatch(request, [&](Response response) { out = std::move(response); });
  return out;
}

}  // namespace

TEST(Router, MatchesPathParameters) {
  Router router;
  std::string seen;
  router.add(Method::get, "/v1/jobs/{id}", [&](const Request& request, Responder respond) {
    seen = request.params.at("id");
    respond(Response::json({{"ok", true}}));
  });
  EXPECT_EQ(call(router, Method::get, "/v1/jobs/42").status, 200u);
  EXPECT_EQ(seen, "42");
}

TEST(Router, UnknownPathIs404AndWrongMethodIs405WithAllow) {
  Router router;
  router.add(Method::get, "/v1/state",
             [](const Request&, Responder respond) { respond(Response::json({})); });
  EXPECT_EQ(call(router, Method::get, "/v1/nothing").status, 404u);
  const auto response = call(router, Method::post, "/v1/state");
  EXPECT_EQ(response.status, 405u);
  ASSERT_EQ(response.headers.size(), 1u);
  EXPECT_EQ(response.headers[0].second, "GET");
}

TEST(Router, HandlerExceptionsBecomeJsonErrors) {
  Router router;
  router.add(Method::post, "/v1/a", [](const Request&, Responder) {
    throw porthos::Error(porthos::ErrorCode::out_of_range, "bad");
  });
  router.add(Method::post, "/v1/b",
             [](const Request&, Responder) { throw std::runtime_error("boom"); });
  EXPECT_EQ(call(router, Method::post, "/v1/a").status, 422u);
  const auto internal = call(router, Method::post, "/v1/b");
  EXPECT_EQ(internal.status, 500u);
  EXPECT_NE(internal.body.find("internal"), std::string::npos);
}

TEST(Router, PerRouteBodyLimit) {
  Router router;
  router.add(
      Method::post, "/v1/scene/import", [](const Request&, Responder) {}, 8 << 20);
  EXPECT_EQ(router.body_limit("/v1/scene/import"), 8u << 20);
  EXPECT_EQ(router.body_limit("/v1/state"), Router::kDefaultBodyLimit);
}

TEST(ParseTarget, DecodesPathAndQuery) {
  std::string path;
  std::map<std::string, std::string> query;
  ASSERT_TRUE(parse_target("/v1/render?camera=kinect&kind=depth&x=a%20b+c", path, query));
  EXPECT_EQ(path, "/v1/render");
  EXPECT_EQ(query["camera"], "kinect");
  EXPECT_EQ(query["x"], "a b c");
  EXPECT_FALSE(parse_target("/v1/%zz", path, query));
  EXPECT_FALSE(parse_target("/v1/%4", path, query));
}
