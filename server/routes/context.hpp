#pragma once
// What the route handlers share: the simulation loop and the immutable scene it runs.

#include <chrono>
#include <string>

#include "http/message.hpp"
#include "perception/kinect_settings.hpp"
#include "perception/octomap_service.hpp"
#include "render/render_service.hpp"
#include "sim/sim_loop.hpp"

namespace porthos::routes {

struct Context {
  sim::SimLoop& sim;
  render::RenderService& render;
  perception::KinectSettings& kinect;
  perception::OctomapService& octomap;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
};

// A ReplyFn that answers a command's outcome on `respond` (errors keep their status).
sim::ReplyFn respond_with(http::Responder respond, unsigned ok_status = 200);

// The request body as a JSON object (400 on malformed JSON or a non-object).
api::Json json_body(const http::Request& request);

}  // namespace porthos::routes
