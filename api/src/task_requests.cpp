#include "porthos/api/task_requests.hpp"

#include "porthos/api/error.hpp"

namespace porthos::api {

namespace {

constexpr double kMaxTaskTimeout = 600.0;  // s

double task_timeout(ObjectReader& in) {
  const double timeout = in.optional_number("timeout").value_or(60.0);
  if (!(timeout > 0.0 && timeout <= kMaxTaskTimeout)) {
    throw Error(ErrorCode::out_of_range, "timeout must be in (0, 600] s of simulated time");
  }
  return timeout;
}

}  // namespace

PickTaskRequest parse_pick_task(const Json& body) {
  ObjectReader in(body);
  PickTaskRequest r;
  r.object = in.string("object");
  if (const auto* grasp = in.optional_object("grasp")) {
    ObjectReader pose(*grasp, in.field("grasp"));
    GraspPose g;
    g.position = numbers<3>(pose.array("position"), pose.field("position"));
    g.orientation = unit_quaternion(pose.array("orientation"), pose.field("orientation"));
    if (const auto frame = pose.optional_string("frame"); frame && *frame != "world") {
      throw Error(ErrorCode::invalid_value,
                  pose.field("frame") + " must be 'world', got '" + *frame + "'");
    }
    pose.finish();
    r.grasp = g;
  }
  r.force = in.optional_number("force").value_or(r.force);
  r.timeout = task_timeout(in);
  r.wait = in.optional_boolean("wait").value_or(false);
  in.finish();
  return r;
}

PlaceTaskRequest parse_place_task(const Json& body) {
  ObjectReader in(body);
  PlaceTaskRequest r;
  r.object = in.string("object");
  r.position = numbers<3>(in.array("position"), in.field("position"));
  if (const auto frame = in.optional_string("frame"); frame && *frame != "world") {
    throw Error(ErrorCode::invalid_value, "frame must be 'world', got '" + *frame + "'");
  }
  r.timeout = task_timeout(in);
  r.wait = in.optional_boolean("wait").value_or(false);
  in.finish();
  return r;
}

}  // namespace porthos::api
