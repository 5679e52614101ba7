#pragma once
// What the route handlers share: the simulation loop and the immutable scene it runs.

#include <chrono>
#include <string>

#include <boost/asio/thread_pool.hpp>

#include "http/message.hpp"
#include "porthos/planning/planning_scene.hpp"
#include "jobs/job_manager.hpp"
#include "perception/kinect_settings.hpp"
#include "perception/octomap_service.hpp"
#include "render/render_service.hpp"
#include "sim/sim_loop.hpp"
#include "world/world_manager.hpp"

namespace porthos::routes {

struct Context {
  sim::SimLoop& sim;
  render::RenderService& render;
  perception::KinectSettings& kinect;
  perception::OctomapService& octomap;
  jobs::JobManager& jobs;
  // Goals are validated here: off the I/O threads, but ahead of the planning queue, so a bad
  // goal is refused at once even while every worker is busy.
  boost::asio::thread_pool& validation;
  world::WorldManager& world;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
};

// The planners' view of the world now: the latest simulation state and OctoMap.
planning::PlanningScenePtr current_planning_scene(Context& context);

// A ReplyFn that answers a command's outcome on `respond` (errors keep their status).
sim::ReplyFn respond_with(http::Responder respond, unsigned ok_status = 200);

// The request body as a JSON object (400 on malformed JSON or a non-object).
api::Json json_body(const http::Request& request);

}  // namespace porthos::routes
