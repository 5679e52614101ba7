# porthos_planning: robot model, collision world, planners, IK, time parameterisation.
# No HTTP and no server dependency: unit-testable alone.
add_library(porthos_planning
  src/diff_drive.cpp)
target_include_directories(porthos_planning PUBLIC include)
target_link_libraries(porthos_planning PUBLIC Eigen3::Eigen)
