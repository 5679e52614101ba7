# porthos_planning: robot model, collision world, planners, IK, time parameterisation.
# No HTTP and no server dependency: unit-testable alone.
add_library(porthos_planning
  src/acm.cpp
  src/arm_planner.cpp
  src/base_collision.cpp
  src/base_placement.cpp
  src/base_planner.cpp
  src/base_trajectory.cpp
  src/cartesian_path.cpp
  src/collision_checker.cpp
  src/diff_drive.cpp
  src/dubins_space.cpp
  src/fcl_geometry.cpp
  src/grasps.cpp
  src/ik.cpp
  src/kinematics.cpp
  src/ompl_support.cpp
  src/planners.cpp
  src/robot_model.cpp
  src/robot_model_mujoco.cpp
  src/shape_distance.cpp
  src/swept_path.cpp
  src/trajectory.cpp
  src/turn_drive_turn.cpp
  src/urdf.cpp
  src/voxel_grid.cpp
  src/whole_body_planner.cpp
  src/whole_body_solve.cpp
  src/whole_body_space.cpp
  src/whole_body_timing.cpp)
target_include_directories(porthos_planning PUBLIC include)
target_link_libraries(porthos_planning PUBLIC porthos_common Eigen3::Eigen mujoco::mujoco fcl octomap octomath
                      porthos_ompl urdfdom::urdfdom_model)
