#include <string>

#include "perception/depth_colormap.hpp"
#include "perception/png.hpp"
#include "perception/point_cloud.hpp"
#include "porthos/api/perception_requests.hpp"
#include "routes/routes.hpp"

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;
using http::Response;

namespace {

constexpr const char* kOverview = "overview";

// Camera by name: "overview" (the free camera) or a camera of the model. 422 when unknown.
render::CameraView camera_view(const model::Scene& scene, const std::string& name) {
  render::CameraView view;
  if (name == kOverview) return view;
  view.camera_id = mj_name2id(scene.model.get(), mjOBJ_CAMERA, name.c_str());
  if (view.camera_id < 0) {
    throw Error(ErrorCode::unknown_camera,
                "unknown camera '" + name + "' (use 'overview' or a model camera)");
  }
  return view;
}

void check_size(render::RenderService& service, std::int64_t width, std::int64_t height) {
  if (!service.wait_ready()) throw Error(ErrorCode::render_unavailable, "rendering is unavailable");
  if (width < 1 || height < 1 || width > service.max_width() || height > service.max_height()) {
    throw Error(ErrorCode::out_of_range, "width and height must be in [1, " +
                                             std::to_string(service.max_width()) + "] x [1, " +
                                             std::to_string(service.max_height()) + "]");
  }
}

// Queues `job` on the render thread; answers 429 when the queue is full, 503 when it failed.
void submit(Context& context, render::RenderService::Job job, const Responder& respond) {
  const bool queued = context.render.submit(std::move(job), [respond](const std::string& error) {
    respond(Response::error(Error(ErrorCode::render_failed, "rendering failed: " + error)));
  });
  if (!queued) throw Error(ErrorCode::render_busy, "render queue is full, retry later");
}

void add_frame_headers(Response& response, const render::Frame& frame) {
  response.headers.emplace_back("X-Sim-Time", std::to_string(frame.sim_time));
  response.headers.emplace_back("X-Sim-Step", std::to_string(frame.step));
  response.headers.emplace_back("X-Render-Ms", std::to_string(frame.render_ms));
}

nlohmann::json kinect_json(const render::KinectModel& k) {
  return {{"realism", k.enabled},
          {"noise", k.noise},
          {"min_range", k.min_range},
          {"max_range", k.max_range},
          {"seed", k.seed}};
}

void get_render(Context& context, const Request& request, const Responder& respond) {
  const auto query = api::parse_render_query(request.query);
  const auto state = context.sim.latest();
  render::RenderRequest job;
  job.view = camera_view(*state->scene, query.camera);
  check_size(context.render, query.width, query.height);
  job.width = static_cast<int>(query.width);
  job.height = static_cast<int>(query.height);
  const bool depth = query.kind == "depth";
  job.rgb = !depth;
  job.depth = depth;
  if (job.view.camera_id < 0) {
    // The overview camera follows the robot unless told where to look.
    job.view.lookat = query.lookat.value_or(
        std::array<double, 3>{state->base_pose.x + 0.2, state->base_pose.y, 0.45});
    job.view.distance = query.distance.value_or(job.view.distance);
    job.view.azimuth = query.azimuth.value_or(job.view.azimuth);
    job.view.elevation = query.elevation.value_or(job.view.elevation);
  }
  auto kinect = context.kinect.get();
  const bool kinect_view = job.view.camera_id == state->scene->robot.kinect_camera();
  kinect.enabled = kinect_view && query.realism.value_or(kinect.enabled);
  const std::uint64_t index = kinect.enabled && depth ? context.kinect.next_frame() : 0;
  submit(
      context,
      [state, job, kinect, index, colormap = query.colormap, kinect_view,
       respond](render::Renderer& renderer) {
        auto frame = renderer.render(*state, job);
        Response response;
        if (job.depth && !colormap.empty()) {
          kinect.apply(frame.depth, index);
          const auto map = colormap == "turbo" ? perception::DepthColormap::turbo
                                               : perception::DepthColormap::gray;
          // The Kinect's range for the Kinect (realism on or off), else what the image shows.
          const auto [near, far] = kinect_view ? std::pair{kinect.min_range, kinect.max_range}
                                               : perception::depth_span(frame.depth);
          response = Response::bytes(
              perception::encode_png_rgb8(perception::colorize_depth(frame.depth, map, near, far),
                                          frame.width, frame.height),
              "image/png");
          response.headers.emplace_back("X-Depth-Range",
                                        std::to_string(near) + "," + std::to_string(far));
        } else if (job.depth) {
          kinect.apply(frame.depth, index);
          response = Response::bytes(
              perception::encode_png_gray16(perception::depth_to_millimetres(frame.depth),
                                            frame.width, frame.height),
              "image/png");
          response.headers.emplace_back("X-Depth-Units", "mm");
        } else {
          response = Response::bytes(
              perception::encode_png_rgb8(frame.rgb, frame.width, frame.height), "image/png");
        }
        add_frame_headers(response, frame);
        respond(std::move(response));
      },
      respond);
}

void get_pointcloud(Context& context, const Request& request, const Responder& respond) {
  const auto query = api::parse_pointcloud_query(request.query);
  const auto state = context.sim.latest();
  render::RenderRequest job;
  job.view = camera_view(*state->scene, query.camera);
  if (job.view.camera_id < 0) {
    throw Error(ErrorCode::unknown_camera, "point clouds come from a model camera, not 'overview'");
  }
  check_size(context.render, query.width, query.height);
  job.width = static_cast<int>(query.width);
  job.height = static_cast<int>(query.height);
  job.rgb = query.rgb;
  job.depth = true;
  auto kinect = context.kinect.get();
  kinect.enabled = job.view.camera_id == state->scene->robot.kinect_camera() &&
                   query.realism.value_or(kinect.enabled);
  const std::uint64_t index = kinect.enabled ? context.kinect.next_frame() : 0;
  const auto frame_kind =
      query.frame == "world" ? perception::CloudFrame::world : perception::CloudFrame::camera;
  submit(
      context,
      [state, job, kinect, index, frame_kind, query, respond](render::Renderer& renderer) {
        auto frame = renderer.render(*state, job);
        kinect.apply(frame.depth, index);
        const auto cloud = perception::depth_to_cloud(frame, frame_kind,
                                                      static_cast<int>(query.stride), query.rgb);
        Response response =
            Response::bytes(perception::encode_pcd_binary(cloud), "application/x-pcd");
        response.headers.emplace_back("X-Points", std::to_string(cloud.points.size()));
        add_frame_headers(response, frame);
        respond(std::move(response));
      },
      respond);
}

void put_kinect_config(Context& context, const Request& request, const Responder& respond) {
  const auto change = api::parse_kinect_config(json_body(request));
  auto model = context.kinect.get();
  model.enabled = change.realism.value_or(model.enabled);
  model.noise = change.noise.value_or(model.noise);
  model.min_range = change.min_range.value_or(model.min_range);
  model.max_range = change.max_range.value_or(model.max_range);
  if (change.seed) model.seed = static_cast<std::uint64_t>(*change.seed);
  if (model.min_range >= model.max_range) {
    throw Error(ErrorCode::out_of_range, "min_range must be below max_range");
  }
  context.kinect.set(model);
  respond(Response::json(kinect_json(model)));
}

}  // namespace

void add_render_routes(http::Router& router, Context& context) {
  router.add(Method::get, "/v1/render", with_context(context, get_render));
  router.add(Method::get, "/v1/pointcloud", with_context(context, get_pointcloud));
  router.add(Method::get, "/v1/kinect/config",
             [&context](const Request&, const Responder& respond) {
               respond(Response::json(kinect_json(context.kinect.get())));
             });
  router.add(Method::put, "/v1/kinect/config", with_context(context, put_kinect_config));
}

}  // namespace porthos::routes
