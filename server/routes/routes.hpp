#pragma once
// Registration of the /v1 API's routes, one function per resource family.

#include "http/router.hpp"
#include "routes/context.hpp"

namespace porthos::routes {

void add_meta_routes(http::Router& router, Context& context);      // health, openapi, robot
void add_state_routes(http::Router& router, Context& context);     // state, control config
void add_command_routes(http::Router& router, Context& context);   // base, arm, gripper
void add_sim_routes(http::Router& router, Context& context);       // pause, resume, step, ...
void add_render_routes(http::Router& router, Context& context);    // render, pointcloud, kinect
void add_octomap_routes(http::Router& router, Context& context);   // octomap and its config
void add_plan_routes(http::Router& router, Context& context);      // plan, jobs, ik, collision
void add_execute_routes(http::Router& router, Context& context);   // execute, traces
void add_scene_routes(http::Router& router, Context& context);     // planning scene objects
void add_task_routes(http::Router& router, Context& context);      // pick and place tasks
void add_stream_routes(http::Router& router, Context& context);    // WebSocket /v1/stream
void add_foxglove_routes(http::Router& router, Context& context);  // Foxglove WebSocket protocol
void add_viewer_routes(http::Router& router, Context& context);    // GET /: the live page

// Every route family above.
void add_all_routes(http::Router& router, Context& context);

}  // namespace porthos::routes
