# porthos_server: simulation loop, controllers, HTTP layer and routes; porthos-server: the binary.
add_library(porthos_server
  control/arm_controller.cpp
  control/base_controller.cpp
  control/base_tracking.cpp
  control/joint_setpoint.cpp
  control/odometry.cpp
  control/pid.cpp
  http/message.cpp
  world/model_composer.cpp
  world/scene_text.cpp
  world/world_manager.cpp
  jobs/job.cpp
  jobs/job_manager.cpp
  motion/arm_execution.cpp
  motion/arm_requests.cpp
  motion/base_execution.cpp
  motion/base_path_monitor.cpp
  motion/base_requests.cpp
  motion/planning_scene_builder.cpp
  perception/octomap_integrator.cpp
  perception/octomap_service.cpp
  perception/png.cpp
  perception/self_filter.cpp
  perception/point_cloud.cpp
  render/kinect_model.cpp
  render/osmesa_context.cpp
  render/render_service.cpp
  render/renderer.cpp
  http/router.cpp
  http/server.cpp
  routes/command_routes.cpp
  routes/context.cpp
  routes/execute_routes.cpp
  routes/json_views.cpp
  routes/meta_routes.cpp
  routes/octomap_routes.cpp
  routes/plan_routes.cpp
  routes/render_routes.cpp
  routes/scene_routes.cpp
  routes/sim_routes.cpp
  routes/state_routes.cpp
  sim/command_checks.cpp
  sim/mujoco_ptr.cpp
  sim/robot_layout.cpp
  sim/scene.cpp
  sim/sim_loop.cpp
  sim/simulation.cpp)
target_include_directories(porthos_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(porthos_server PUBLIC PORTHOS_VERSION="${PROJECT_VERSION}")
target_link_libraries(porthos_server PUBLIC
  porthos_api porthos_planning
  mujoco::mujoco Boost::headers spdlog::spdlog nlohmann_json::nlohmann_json Threads::Threads
  PkgConfig::OSMESA PNG::PNG octomap octomath tinyxml2::tinyxml2)

add_executable(porthos-server main.cpp)
target_compile_definitions(porthos-server PRIVATE PORTHOS_MJCF_DIR="${PORTHOS_MJCF_DIR}")
target_link_libraries(porthos-server PRIVATE porthos_server CLI11::CLI11)

add_executable(porthos-snapshot snapshot_main.cpp)
target_compile_definitions(porthos-snapshot PRIVATE PORTHOS_MJCF_DIR="${PORTHOS_MJCF_DIR}")
target_link_libraries(porthos-snapshot PRIVATE porthos_server CLI11::CLI11)
