// Strict parsing of request bodies: every malformed input is a 400/422 Error naming the field.

#include <gtest/gtest.h>

#include "porthos/api/error.hpp"
#include "porthos/api/requests.hpp"

#include <set>

using namespace porthos::api;

namespace {

int status_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& error) {
    return http_status(error);
  }
  return 0;
}

std::string code_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& error) {
    return std::string(porthos::to_string(error.code()));
  }
  return "";
}

std::string message_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

}  // namespace

TEST(ApiRequests, BaseVelocityParses) {
  const auto request = parse_base_velocity(parse_object(R"({"v":0.2,"omega":-0.1,"duration":2})"));
  EXPECT_DOUBLE_EQ(request.v, 0.2);
  EXPECT_DOUBLE_EQ(request.omega, -0.1);
  EXPECT_DOUBLE_EQ(*request.duration, 2.0);
}

TEST(ApiRequests, MalformedJsonIs400) {
  EXPECT_EQ(code_of([] { parse_object("{\"v\": 0.2,"); }), "malformed_json");
  EXPECT_EQ(code_of([] { parse_object("[1, 2]"); }), "invalid_type");
  EXPECT_EQ(code_of([] { parse_object("{\"v\": NaN}"); }), "malformed_json");
  EXPECT_EQ(status_of([] { parse_object("{\"v\": NaN}"); }), 400);
}

TEST(ApiRequests, WrongTypesMissingAndUnknownFieldsAre400) {
  EXPECT_EQ(code_of([] { parse_base_velocity(parse_object(R"({"v":"fast","omega":0})")); }),
            "invalid_type");
  EXPECT_EQ(code_of([] { parse_base_velocity(parse_object(R"({"v":0.1})")); }), "missing_field");
  EXPECT_EQ(code_of([] { parse_base_velocity(parse_object(R"({"v":0.1,"omgea":0})")); }),
            "missing_field");
  EXPECT_EQ(code_of([] { parse_base_velocity(parse_object(R"({"v":0.1,"omega":0,"x":1})")); }),
            "unknown_field");
}

TEST(ApiRequests, AnUnknownFieldSuggestsTheFix) {
  // A synonym, a typo, and nothing close: each lists the fields the object takes.
  const auto synonym =
      message_of([] { parse_base_velocity(parse_object(R"({"v":0.1,"omega":0,"time":2})")); });
  EXPECT_EQ(synonym,
            "unknown field 'time': did you mean 'duration'? (the body takes: duration omega v)");
  const auto typo =
      message_of([] { parse_base_velocity(parse_object(R"({"v":0.1,"omega":0,"durration":2})")); });
  EXPECT_NE(typo.find("did you mean 'duration'?"), std::string::npos) << typo;
  const auto nothing_close =
      message_of([] { parse_base_velocity(parse_object(R"({"v":0.1,"omega":0,"x":1})")); });
  EXPECT_EQ(nothing_close.find("did you mean"), std::string::npos) << nothing_close;
  EXPECT_NE(nothing_close.find("(the body takes: duration omega v)"), std::string::npos);
}

TEST(ApiRequests, InfiniteNumbersAre400) {
  EXPECT_EQ(code_of([] { parse_base_velocity(parse_object(R"({"v":1e999,"omega":0})")); }),
            "invalid_number");
}

TEST(ApiRequests, NonPositiveDurationIs422) {
  EXPECT_EQ(
      status_of([] { parse_base_velocity(parse_object(R"({"v":0,"omega":0,"duration":0})")); }),
      422);
}

TEST(ApiRequests, ArmJoints) {
  const auto request = parse_arm_joints(parse_object(R"({"positions":{"elbow_pitch":0.5}})"));
  EXPECT_DOUBLE_EQ(request.positions.at("elbow_pitch"), 0.5);
  EXPECT_EQ(status_of([] { parse_arm_joints(parse_object(R"({"positions":{}})")); }), 422);
  EXPECT_EQ(status_of([] { parse_arm_joints(parse_object(R"({"positions":{"a":true}})")); }), 400);
  EXPECT_EQ(status_of([] { parse_arm_joints(parse_object(R"({"positions":[0.5]})")); }), 400);
}

TEST(ApiRequests, Gripper) {
  EXPECT_EQ(parse_gripper(parse_object(R"({"command":"close"})")).kind,
            GripperRequest::Kind::close);
  EXPECT_DOUBLE_EQ(parse_gripper(parse_object(R"({"opening":0.01})")).opening, 0.01);
  EXPECT_EQ(status_of([] { parse_gripper(parse_object(R"({"command":"squeeze"})")); }), 422);
  EXPECT_EQ(status_of([] { parse_gripper(parse_object(R"({})")); }), 400);
  EXPECT_EQ(status_of([] { parse_gripper(parse_object(R"({"command":"open","opening":0.01})")); }),
            400);
}

TEST(ApiRequests, RateAndStep) {
  EXPECT_FALSE(parse_rate(parse_object(R"({"rtf":"max"})")).rtf.has_value());
  EXPECT_DOUBLE_EQ(*parse_rate(parse_object(R"({"rtf":2.5})")).rtf, 2.5);
  EXPECT_EQ(status_of([] { parse_rate(parse_object(R"({"rtf":"fast"})")); }), 422);
  EXPECT_EQ(parse_step(parse_object(R"({"steps":10})")).steps, 10);
  EXPECT_EQ(parse_step(parse_object("")).steps, 1);
  EXPECT_EQ(status_of([] { parse_step(parse_object(R"({"steps":1.5})")); }), 400);
}

TEST(ApiRequests, ErrorBodiesAreValidUtf8WhateverTheMessage) {
  const auto json =
      nlohmann::json::parse(error_body(Error(ErrorCode::unknown_route, "no route for /\xff\xc3(")));
  EXPECT_EQ(json["error"]["code"], "unknown_route");
  EXPECT_EQ(json["error"]["message"], "no route for /\xef\xbf\xbd\xef\xbf\xbd(");
}

TEST(ApiRequests, EveryErrorCodeHasOneNameAndAStatus) {
  std::set<std::string> names;
  for (const auto code : porthos::all_error_codes()) {
    const auto name = std::string(porthos::to_string(code));
    EXPECT_TRUE(names.insert(name).second) << name;
    EXPECT_EQ(porthos::error_code_from_string(name), code);
    const int status = http_status(Error(code, ""));
    EXPECT_TRUE(status >= 400 && status < 600) << name;
  }
}

TEST(ApiRequests, ErrorJsonShape) {
  const auto json = nlohmann::json::parse(error_body(Error(ErrorCode::out_of_range, "nope")));
  EXPECT_EQ(json["error"]["code"], "out_of_range");
  EXPECT_EQ(json["error"]["message"], "nope");
}
