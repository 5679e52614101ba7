// The HTTP layer's pure parts: routing, request targets, header framing, the access policy,
// answer heads.

#include <gtest/gtest.h>

#include "http/access_policy.hpp"
#include "http/framing.hpp"
#include "http/response_head.hpp"
#include "http/router.hpp"

using namespace porthos::http;
using porthos::ErrorCode;

namespace {

Request make_request(Method method, const std::string& target, std::string body = "",
                     std::string content_type = "") {
  Request request;
  request.method = method;
  request.target = target;
  parse_target(target, request);
  request.body = std::move(body);
  request.content_type = std::move(content_type);
  return request;
}

Response call(const Router& router, const Request& request) {
  Response out;
  out.status = 0;
  router.dispatch(request, [&](Response response) { out = std::move(response); });
  return out;
}

Response call(const Router& router, Method method, const std::string& target) {
  return call(router, make_request(method, target));
}

ErrorCode code_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const porthos::Error& error) {
    return error.code();
  }
  return ErrorCode::unprocessable;  // "no error" for these tests
}

}  // namespace

TEST(Router, MatchesPathParameters) {
  Router router;
  std::string seen;
  router.add(Method::get, "/v1/jobs/{id}", [&](const Request& request, const Responder& respond) {
    seen = request.params.at("id");
    respond(Response::json({{"ok", true}}));
  });
  EXPECT_EQ(call(router, Method::get, "/v1/jobs/42").status, 200u);
  EXPECT_EQ(seen, "42");
  // An encoded slash stays inside its segment: it names a job "a/b", not a path /a/b.
  EXPECT_EQ(call(router, Method::get, "/v1/jobs/a%2Fb").status, 200u);
  EXPECT_EQ(seen, "a/b");
  EXPECT_EQ(call(router, Method::get, "/v1/jobs/a/b").status, 404u);
}

TEST(Router, UnknownPathIs404WrongMethodIs405AndOptionsListsTheMethods) {
  Router router;
  router.add(Method::get, "/v1/state",
             [](const Request&, const Responder& respond) { respond(Response::json({})); });
  EXPECT_EQ(call(router, Method::get, "/v1/nothing").status, 404u);
  const auto response = call(router, Method::post, "/v1/state");
  EXPECT_EQ(response.status, 405u);
  ASSERT_EQ(response.headers.size(), 1u);
  EXPECT_EQ(response.headers[0].second, "GET, OPTIONS");
  const auto options = call(router, Method::options, "/v1/state");
  EXPECT_EQ(options.status, 204u);
  EXPECT_TRUE(options.body.empty());
}

TEST(Router, HandlerExceptionsBecomeJsonErrors) {
  Router router;
  router.add(Method::post, "/v1/a", [](const Request&, const Responder&) {
    throw porthos::Error(porthos::ErrorCode::out_of_range, "bad");
  });
  router.add(Method::post, "/v1/b",
             [](const Request&, const Responder&) { throw std::runtime_error("boom"); });
  router.add(Method::post, "/v1/c", [](const Request&, const Responder&) { throw 42; });
  EXPECT_EQ(call(router, Method::post, "/v1/a").status, 422u);
  const auto internal = call(router, Method::post, "/v1/b");
  EXPECT_EQ(internal.status, 500u);
  EXPECT_NE(internal.body.find("internal"), std::string::npos);
  EXPECT_EQ(call(router, Method::post, "/v1/c").status, 500u);
}

TEST(Router, BodiesMustHaveTheRoutesMediaType) {
  Router router;
  router.add(Method::post, "/v1/json",
             [](const Request&, const Responder& respond) { respond(Response::json({})); });
  router.add(Method::post, "/v1/scene/import",
             [](const Request&, const Responder& respond) { respond(Response::json({})); },
             {8 << 20, "text/plain"});
  EXPECT_EQ(call(router, make_request(Method::post, "/v1/json", "{}", "application/json")).status,
            200u);
  EXPECT_EQ(call(router, make_request(Method::post, "/v1/json", "{}", "text/plain")).status, 415u);
  EXPECT_EQ(call(router, make_request(Method::post, "/v1/json", "{}", "")).status, 415u);
  EXPECT_EQ(call(router, make_request(Method::post, "/v1/json")).status, 200u);  // no body
  EXPECT_EQ(call(router, make_request(Method::post, "/v1/scene/import", "x", "text/plain")).status,
            200u);
  EXPECT_EQ(router.options(Method::post, {"v1", "scene", "import"})->body_limit, 8u << 20);
  EXPECT_EQ(router.max_body_limit(), 8u << 20);
}

TEST(ParseTarget, DecodesPathAndQueryStrictly) {
  auto request = make_request(Method::get, "/v1/render?camera=kinect&kind=depth&x=a%20b+c");
  EXPECT_EQ(request.path, "/v1/render");
  EXPECT_EQ(request.query["camera"], "kinect");
  EXPECT_EQ(request.query["x"], "a b c");
  for (const char* bad :
       {"/v1/%zz", "/v1/%4", "/%FF", "/v1/jobs/%C3%28", "/v1/render?%FF=1", "/v1/render?camera=%FF",
        "/v1/render?width=16%00zzz", "/v1/render?width=1&width=2", "/v1/\x01"}) {
    EXPECT_EQ(code_of([&] { make_request(Method::get, bad); }), ErrorCode::malformed_http) << bad;
  }
  EXPECT_TRUE(is_clean_utf8("caf\xc3\xa9 \xe2\x82\xac"));
  EXPECT_FALSE(is_clean_utf8("\xc0\xaf"));          // overlong
  EXPECT_FALSE(is_clean_utf8("\xed\xa0\x80"));      // a surrogate
  EXPECT_FALSE(is_clean_utf8("\xf4\x90\x80\x80"));  // beyond U+10FFFF
}

TEST(Framing, RefusesWhatTwoParsersCouldSplitDifferently) {
  const std::string start = "POST /v1/sim/pause HTTP/1.1\r\nHost: 127.0.0.1:8080\r\n";
  EXPECT_FALSE(check_framing(start + "Content-Length: 2\r\n\r\n"));
  EXPECT_FALSE(check_framing(start + "Transfer-Encoding: chunked\r\n\r\n"));
  for (const char* bad :
       {"Transfer-Encoding: gzip\r\n", "Transfer-Encoding: chunked, identity\r\n",
        "Transfer-Encoding: xchunked\r\n",
        "Transfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n",
        "Content-Length: 2\r\nContent-Length: 2\r\n", "Content-Length: 2, 2\r\n",
        "Content-Length: +2\r\n", "Content-Length: 2\r\nTransfer-Encoding: chunked\r\n",
        "X-Long: a\r\n b\r\n"}) {
    const auto error = check_framing(start + bad + "\r\n");
    ASSERT_TRUE(error) << bad;
    EXPECT_EQ(error->code(), ErrorCode::malformed_http) << bad;
  }
  EXPECT_EQ(check_framing("GET / HTTP/1.1\r\n\r\n")->code(), ErrorCode::missing_host);
  EXPECT_EQ(check_framing("GET / HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n")->code(),
            ErrorCode::bad_host);
}

TEST(Framing, WhatIsNotAnHttpRequestLineIsMalformedBeforeAnyHeaderComplaint) {
  for (const char* line : {"\x01 NOT HTTP AT ALL", "GET /", "GET  HTTP/1.1", "GET / HTTP/2.0",
                           " GET / HTTP/1.1", "G(T / HTTP/1.1", ""}) {
    const auto error = check_framing(std::string(line) + "\r\n\r\n");
    ASSERT_TRUE(error) << line;
    EXPECT_EQ(error->code(), ErrorCode::malformed_http) << line;
  }
  EXPECT_FALSE(check_framing("M-SEARCH /x?a=b HTTP/1.0\r\nHost: a\r\n\r\n"));
}

TEST(AccessPolicy, HostOriginAndToken) {
  AccessPolicy policy;
  policy.hosts = default_hosts("127.0.0.1", 8080, {"robot.lab"});
  policy.origins = {"https://dashboard.lab"};
  auto request = make_request(Method::post, "/v1/sim/pause");
  request.headers = {{"host", "127.0.0.1:8080"}};
  EXPECT_FALSE(check_access(policy, request, false));
  request.headers = {{"host", "robot.lab:8080"}};
  EXPECT_FALSE(check_access(policy, request, false));
  request.headers = {{"host", "attacker.example:8080"}};
  EXPECT_EQ(check_access(policy, request, false)->code(), ErrorCode::bad_host);
  request.headers = {{"host", "localhost:8080"}, {"origin", "http://evil.example"}};
  EXPECT_EQ(check_access(policy, request, false)->code(), ErrorCode::forbidden_origin);
  request.headers = {{"host", "localhost:8080"}, {"origin", "http://localhost:8080"}};
  EXPECT_FALSE(check_access(policy, request, false));  // the server's own page
  request.headers = {{"host", "localhost:8080"}, {"origin", "https://dashboard.lab"}};
  EXPECT_FALSE(check_access(policy, request, false));
  request.headers = {{"host", "localhost:8080"}, {"sec-fetch-site", "cross-site"}};
  EXPECT_EQ(check_access(policy, request, false)->code(), ErrorCode::forbidden_origin);

  policy.token = "s3cret";
  request.headers = {{"host", "localhost:8080"}};
  EXPECT_EQ(check_access(policy, request, false)->code(), ErrorCode::unauthorized);
  EXPECT_FALSE(check_access(policy, request, true));  // a public route
  request.headers = {{"host", "localhost:8080"}, {"authorization", "Bearer s3cret"}};
  EXPECT_FALSE(check_access(policy, request, false));
  request.headers = {{"host", "localhost:8080"}, {"authorization", "Bearer s3cre"}};
  EXPECT_EQ(check_access(policy, request, false)->code(), ErrorCode::unauthorized);
  auto ws = make_request(Method::get, "/v1/stream?token=s3cret");
  ws.headers = {{"host", "localhost:8080"}};
  EXPECT_EQ(check_access(policy, ws, false)->code(), ErrorCode::unauthorized);
  EXPECT_FALSE(check_access(policy, ws, false, true));
  EXPECT_TRUE(constant_time_equal("abc", "abc"));
  EXPECT_FALSE(constant_time_equal("abc", "abd"));
  EXPECT_FALSE(constant_time_equal("abc", "abcd"));
}

namespace {

std::string head_of(const Response& response, unsigned version = 11, bool keep_alive = true) {
  std::string out = "left over from the last answer";
  write_response_head(out, response, response.payload().size(), version, keep_alive);
  return out;
}

}  // namespace

TEST(ResponseHead, StatusFieldsAndLengthEndedByABlankLine) {
  auto response =
      Response::shared(std::make_shared<const std::string>("{\"a\":1}"), "application/json");
  response.headers.emplace_back("Location", "/v1/jobs/7");
  EXPECT_EQ(head_of(response),
            "HTTP/1.1 200 OK\r\nServer: porthos\r\nContent-Type: application/json\r\n"
            "X-Content-Type-Options: nosniff\r\nLocation: /v1/jobs/7\r\n"
            "Content-Length: 7\r\n\r\n");
  EXPECT_EQ(response.payload(), "{\"a\":1}");
}

TEST(ResponseHead, ConnectionTokensFollowTheVersionAndKeepAlive) {
  const auto error = Response::error(porthos::Error(ErrorCode::not_found, "no"));
  EXPECT_EQ(head_of(error).find("Connection"), std::string::npos);  // 1.1 stays open
  EXPECT_NE(head_of(error, 11, false).find("\r\nConnection: close\r\n"), std::string::npos);
  EXPECT_NE(head_of(error, 10, true).find("\r\nConnection: keep-alive\r\n"), std::string::npos);
  EXPECT_EQ(head_of(error, 10, false).find("Connection"), std::string::npos);  // 1.0 closes
  EXPECT_EQ(head_of(error, 10, false).rfind("HTTP/1.0 404 Not Found\r\n", 0), 0u);
  // A route's own token (426's Upgrade) and the close share one field.
  const auto upgrade = Response::error(porthos::Error(ErrorCode::upgrade_required, "ws"));
  const auto closing = head_of(upgrade, 11, false);
  EXPECT_NE(closing.find("\r\nConnection: Upgrade, close\r\n"), std::string::npos);
  EXPECT_NE(closing.find("\r\nUpgrade: websocket\r\n"), std::string::npos);
  EXPECT_NE(head_of(upgrade).find("\r\nConnection: Upgrade\r\n"), std::string::npos);
}

TEST(ResponseHead, NoContentHasNoLengthAndNoBody) {
  Response options;
  options.status = 204;
  options.content_type.clear();
  const auto head = head_of(options);
  EXPECT_EQ(head.rfind("HTTP/1.1 204 No Content\r\n", 0), 0u);
  EXPECT_EQ(head.find("Content-Length"), std::string::npos);
  EXPECT_EQ(head.find("\r\nContent-Type:"), std::string::npos);
  options.body = "x";
  EXPECT_THROW(head_of(options), std::invalid_argument);
}

TEST(ResponseHead, RefusesFieldsThatCouldSplitTheHeadOrReframeIt) {
  for (const auto& [name, value] :
       std::vector<std::pair<std::string, std::string>>{{"X-Sim-Time", "1\r\nSet-Cookie: a=b"},
                                                        {"X-Sim-Time", "1\nx"},
                                                        {"X-Sim-Time", std::string("1\0", 2)},
                                                        {"X-Sim-Time", "1\x01"},
                                                        {"X-Sim-Time", "1\x7f"},
                                                        {"Connection", "close"},
                                                        {"Connection", "keep-alive"},
                                                        {"Content-Type", "text/plain"},
                                                        {"Server", "other"},
                                                        {"Bad Name", "1"},
                                                        {"", "1"},
                                                        {"content-length", "5"},
                                                        {"Transfer-Encoding", "chunked"}}) {
    Response response;
    response.headers.emplace_back(name, value);
    EXPECT_THROW(head_of(response), std::invalid_argument) << name << ": " << value;
  }
  Response content_type;
  content_type.content_type = "text/html\r\nX-Evil: 1";
  EXPECT_THROW(head_of(content_type), std::invalid_argument);
  Response two_upgrades = Response::error(porthos::Error(ErrorCode::upgrade_required, "ws"));
  two_upgrades.headers.emplace_back("Connection", "Upgrade");
  EXPECT_THROW(head_of(two_upgrades), std::invalid_argument);
  Response tab;  // a tab is a field value's own character
  tab.headers.emplace_back("X-Depth-Units", "mm\tmm");
  EXPECT_NE(head_of(tab).find("\r\nX-Depth-Units: mm\tmm\r\n"), std::string::npos);
}
