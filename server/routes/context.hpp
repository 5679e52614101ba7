#pragma once
// What the route handlers share: the services of the server, and the small helpers every route
// family uses to answer (parse -> check -> submit -> respond).

#include <chrono>
#include <string>

#include <boost/asio/thread_pool.hpp>
#include <nlohmann/json.hpp>

#include "http/message.hpp"
#include "jobs/job_manager.hpp"
#include "motion/motion_service.hpp"
#include "perception/kinect_settings.hpp"
#include "perception/octomap_service.hpp"
#include "porthos/api/json_input.hpp"
#include "render/render_service.hpp"
#include "routes/job_views.hpp"
#include "routes/live_hub.hpp"
#include "sim/sim_loop.hpp"
#include "tasks/task_runner.hpp"
#include "world/world_manager.hpp"

namespace porthos::routes {

struct Context {
  sim::SimLoop& sim;
  render::RenderService& render;
  perception::KinectSettings& kinect;
  perception::OctomapService& octomap;
  jobs::JobManager& jobs;
  motion::MotionService& motion;
  // Off the I/O threads, one at a time: goal validation, world changes, IK, path monitors.
  boost::asio::thread_pool& validation;
  world::WorldManager& world;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  // The live view's publisher (WebSocket routes); without it those routes are not served. Not
  // owned: its owner destroys it before the I/O context its timer belongs to.
  LiveHub* live = nullptr;
  // Pick and place; without it the task routes answer 503. Not owned.
  tasks::TaskRunner* tasks = nullptr;
};

// A simulation command's reply that answers `respond` with render(value), or the error.
template <class T, class Render>
sim::Reply<T> respond_with(http::Responder respond, Render render, unsigned ok_status = 200) {
  return [respond = std::move(respond), render = std::move(render), ok_status](Result<T> result) {
    if (!result.ok()) {
      respond(http::Response::error(result.error()));
    } else {
      respond(http::Response::json(render(result.value()), ok_status));
    }
  };
}

// A route handler made of a function of (context, request, respond).
template <class Fn>
http::Handler with_context(Context& context, Fn fn) {
  return [&context, fn](const http::Request& request, const http::Responder& respond) {
    fn(context, request, respond);
  };
}

// Answers a job that was accepted (202 with the job, or the finished job when `wait`), cut down to
// `fields`, or the error that refused it.
motion::MotionService::Accepted respond_job(http::Responder respond, bool wait,
                                            FieldSelection fields = {});

// The job `id`, or Error unknown_job.
jobs::JobPtr find_job(const Context& context, const std::string& id);

// The request body as a JSON object (400 on malformed JSON or a non-object).
api::Json json_body(const http::Request& request);

}  // namespace porthos::routes
