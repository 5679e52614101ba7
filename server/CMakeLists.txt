# The server, one library per folder. Each links only the layers below it, so an include that
# points the wrong way fails to build (see docs/DESIGN.md for the picture):
#
#   model <- control <- execution <- sim <- render <- perception
#                                    sim <- world
#                   execution, planning <- jobs
#              sim, world, perception, jobs <- motion <- tasks
#                                      api <- http
#                                 everything <- routes <- porthos-server
#
# porthos_common, porthos_api and porthos_planning (the folders beside server/) are below them all.

function(porthos_layer name)
  cmake_parse_arguments(LAYER "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(porthos_${name} ${LAYER_SOURCES})
  # Each layer's headers are reachable only through an include root of its own that holds just
  # its folder ("model/scene.hpp"), and only targets that link the layer get that root: an
  # include of a layer above is "file not found".
  set(root "${CMAKE_CURRENT_BINARY_DIR}/include_roots/${name}")
  file(MAKE_DIRECTORY "${root}")
  file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}/${name}" "${root}/${name}" SYMBOLIC)
  target_include_directories(porthos_${name} PUBLIC "${root}")
  target_link_libraries(porthos_${name} PUBLIC ${LAYER_DEPENDS})
endfunction()

porthos_layer(model
  SOURCES model/mujoco_ptr.cpp model/robot_layout.cpp model/scene.cpp
  DEPENDS porthos_common porthos_planning mujoco::mujoco spdlog::spdlog)
porthos_layer(control
  SOURCES control/arm_controller.cpp control/base_controller.cpp control/base_tracking.cpp
          control/grip.cpp control/joint_setpoint.cpp control/odometry.cpp control/pid.cpp
  DEPENDS porthos_model)
porthos_layer(execution
  SOURCES execution/arm_execution.cpp execution/base_execution.cpp execution/contacts.cpp
  DEPENDS porthos_control)
porthos_layer(sim
  SOURCES sim/command_checks.cpp sim/divergence_guard.cpp sim/robot_contacts.cpp sim/sim_loop.cpp
          sim/simulation.cpp
  DEPENDS porthos_execution Threads::Threads)
porthos_layer(render
  SOURCES render/kinect_model.cpp render/osmesa_context.cpp render/render_service.cpp
          render/renderer.cpp
  DEPENDS porthos_sim PkgConfig::OSMESA)
porthos_layer(perception
  SOURCES perception/depth_colormap.cpp perception/octomap_integrator.cpp perception/octree_update.cpp
          perception/voxel_box.cpp
          perception/octomap_service.cpp perception/png.cpp
          perception/point_cloud.cpp perception/self_filter.cpp
  DEPENDS porthos_render PNG::PNG octomap octomath)
porthos_layer(world
  SOURCES world/model_composer.cpp world/planning_scene_builder.cpp world/scene_text.cpp
          world/world_manager.cpp
  DEPENDS porthos_sim porthos_api tinyxml2::tinyxml2)
porthos_layer(jobs
  SOURCES jobs/job.cpp jobs/job_manager.cpp
  DEPENDS porthos_execution nlohmann_json::nlohmann_json)
porthos_layer(motion
  SOURCES motion/base_defaults.cpp motion/base_path_monitor.cpp motion/motion_service.cpp
          motion/whole_body_listener.cpp
  DEPENDS porthos_jobs porthos_world porthos_perception Boost::headers)
porthos_layer(tasks
  SOURCES tasks/task_run.cpp tasks/task_runner.cpp tasks/task_stages.cpp
  DEPENDS porthos_motion)
porthos_layer(http
  SOURCES http/access_policy.cpp http/framing.cpp http/message.cpp http/response_head.cpp
          http/router.cpp http/server.cpp
          http/websocket_session.cpp
  DEPENDS porthos_api Boost::headers spdlog::spdlog Threads::Threads)
porthos_layer(routes
  SOURCES routes/arm_requests.cpp routes/base_requests.cpp routes/command_routes.cpp
          routes/context.cpp routes/execute_routes.cpp routes/job_views.cpp routes/json_views.cpp
          routes/meta_routes.cpp routes/octomap_routes.cpp routes/plan_requests.cpp routes/plan_routes.cpp
          routes/render_routes.cpp routes/scene_routes.cpp routes/sim_routes.cpp
          routes/state_document_cache.cpp routes/state_routes.cpp routes/stream_routes.cpp routes/foxglove_routes.cpp
          routes/foxglove_messages.cpp routes/foxglove_images.cpp routes/live_hub.cpp routes/viewer_routes.cpp
          routes/task_routes.cpp routes/whole_body_requests.cpp
  DEPENDS porthos_http porthos_motion porthos_tasks)
target_compile_definitions(porthos_routes PUBLIC PORTHOS_VERSION="${PROJECT_VERSION}")
porthos_embed(porthos_routes ${PROJECT_SOURCE_DIR}/viewer/index.html viewer_index_html)
porthos_embed(porthos_routes ${PROJECT_SOURCE_DIR}/viewer/viewer.js viewer_js)
porthos_embed(porthos_routes ${PROJECT_SOURCE_DIR}/viewer/scene3d.js viewer_scene3d_js)
# The page's 3-D view uses three.js, from npm with the committed lock file (viewer/install.sh,
# a no-op when installed), compiled in so the page needs no network besides the server.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/viewer/package-lock.json)
execute_process(COMMAND bash ${PROJECT_SOURCE_DIR}/viewer/install.sh RESULT_VARIABLE three_installed)
set(three ${PROJECT_SOURCE_DIR}/viewer/node_modules/three)
if(NOT three_installed EQUAL 0 OR NOT EXISTS ${three}/build/three.core.js)
  message(FATAL_ERROR "viewer/install.sh failed: the live page needs three.js from npm")
endif()
porthos_embed(porthos_routes ${three}/build/three.module.js three_module_js)
porthos_embed(porthos_routes ${three}/build/three.core.js three_core_js)
porthos_embed(porthos_routes ${three}/examples/jsm/controls/OrbitControls.js orbit_controls_js)

# Everything the binaries, tests and benchmarks link.
add_library(porthos_server INTERFACE)
target_link_libraries(porthos_server INTERFACE porthos_routes)

add_executable(porthos-server main.cpp)
target_compile_definitions(porthos-server PRIVATE PORTHOS_MJCF_DIR="${PORTHOS_MJCF_DIR}")
target_link_libraries(porthos-server PRIVATE porthos_server CLI11::CLI11)

add_executable(porthos-snapshot snapshot_main.cpp)
target_compile_definitions(porthos-snapshot PRIVATE PORTHOS_MJCF_DIR="${PORTHOS_MJCF_DIR}")
target_link_libraries(porthos-snapshot PRIVATE porthos_render porthos_perception CLI11::CLI11)
