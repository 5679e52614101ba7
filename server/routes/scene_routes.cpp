#include <boost/asio/post.hpp>

#include "porthos/api/query_input.hpp"
#include "porthos/api/scene_requests.hpp"
#include "routes/json_views.hpp"
#include "routes/routes.hpp"
#include "world/planning_scene_builder.hpp"
#include "world/scene_text.hpp"

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;
using http::Response;

namespace {

constexpr std::size_t kSceneTextLimit = 8 << 20;  // 8 MiB

std::array<double, 4> wxyz(const std::array<double, 4>& xyzw) {
  return {xyzw[3], xyzw[0], xyzw[1], xyzw[2]};
}

// An API object as a world object, its pose in the world.
world::SceneObject scene_object(const api::ObjectRequest& r, const sim::StateSnapshot& state) {
  world::SceneObject object;
  object.name = r.name;
  object.dynamic = r.dynamic;
  object.mass = r.mass;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(r.position[0], r.position[1], r.position[2]);
  pose.linear() =
      Eigen::Quaterniond(r.orientation[3], r.orientation[0], r.orientation[1], r.orientation[2])
          .toRotationMatrix();
  if (r.frame == Frame::base) pose = world::base_pose(*state.scene, state) * pose;
  const Eigen::Quaterniond q(pose.linear());
  object.position = {pose.translation().x(), pose.translation().y(), pose.translation().z()};
  object.quaternion = {q.w(), q.x(), q.y(), q.z()};
  for (const auto& s : r.shapes) {
    world::ObjectShape shape;
    if (s.type == "box") {
      shape.type = world::ObjectShape::Type::box;
      shape.size = {s.size[0] / 2, s.size[1] / 2, s.size[2] / 2};
    } else if (s.type == "cylinder") {
      shape.type = world::ObjectShape::Type::cylinder;
      shape.size = {s.radius, s.length / 2, 0};
    } else {
      shape.type = world::ObjectShape::Type::sphere;
      shape.size = {s.radius, 0, 0};
    }
    shape.position = s.position;
    shape.quaternion = wxyz(s.orientation);
    if (s.rgba) {
      shape.rgba = *s.rgba;
    } else if (r.rgba) {
      shape.rgba = *r.rgba;
    }
    object.shapes.push_back(shape);
  }
  return object;
}

// Runs a world change on the (serialised) validation thread and answers with the scene after it.
void change_world(Context& context, std::function<void()> change, const Responder& respond,
                  unsigned status = 200) {
  context.motion.post_checked(
      [&context, change = std::move(change), respond, status] {
        change();
        respond(Response::json(world_json(context.world.describe()), status));
      },
      [respond](const Error& error) { respond(Response::error(error)); });
}

}  // namespace

void add_scene_routes(http::Router& router, Context& context) {
  router.add(
      Method::get, "/v1/scene", [&context](const Request& request, const Responder& respond) {
        api::QueryReader in(request.query);
        const auto format = in.string("format").value_or("json");
        in.finish();
        if (format == "scene") {
          respond(Response::bytes(
              world::write_scene_text(context.sim.scene()->name, context.world.added_objects()),
              "text/plain"));
          return;
        }
        if (format != "json")
          throw Error(ErrorCode::invalid_value, "format must be 'json' or 'scene'");
        respond(Response::json(world_json(context.world.describe())));
      });

  router.add(Method::post, "/v1/scene/objects",
             [&context](const Request& request, const Responder& respond) {
               const auto spec = api::parse_object_request(json_body(request));
               auto object = scene_object(spec, *context.sim.latest());
               change_world(
                   context, [&context, object] { context.world.add_objects({object}, false); },
                   respond, 201);
             });

  router.add(Method::del, "/v1/scene/objects/{name}",
             [&context](const Request& request, const Responder& respond) {
               const std::string name = request.params.at("name");
               change_world(
                   context, [&context, name] { context.world.remove_object(name); }, respond);
             });

  router.add(
      Method::post, "/v1/scene/attach",
      [&context](const Request& request, const Responder& respond) {
        const auto spec = api::parse_attach(json_body(request));
        change_world(
            context,
            [&context, spec] { context.world.attach(spec.object, spec.link, spec.touch_links); },
            respond);
      });

  router.add(Method::post, "/v1/scene/detach",
             [&context](const Request& request, const Responder& respond) {
               const auto object = api::parse_detach(json_body(request));
               change_world(
                   context, [&context, object] { context.world.detach(object); }, respond);
             });

  router.add(
      Method::post, "/v1/scene/import",
      [&context](const Request& request, const Responder& respond) {
        const auto parsed = world::parse_scene_text(request.body);
        change_world(
            context,
            [&context, objects = parsed.objects] { context.world.add_objects(objects, true); },
            respond);
      },
      {kSceneTextLimit, "text/plain"});
}

}  // namespace porthos::routes
