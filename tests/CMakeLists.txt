find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(porthos_unit_tests
  unit/test_api_requests.cpp
  unit/test_base_planning.cpp
  unit/test_controllers.cpp
  unit/test_diff_drive.cpp
  unit/test_executions.cpp
  unit/test_grip.cpp
  unit/test_jobs.cpp
  unit/test_joint_setpoint.cpp
  unit/test_model.cpp
  unit/test_obb.cpp
  unit/test_validity_memo.cpp
  unit/test_stepped_motion_validator.cpp
  unit/test_octomap_fast.cpp
  unit/test_perception.cpp
  unit/test_planning.cpp
  unit/test_pid.cpp
  unit/test_router.cpp
  unit/test_sim_loop.cpp
  unit/test_tasks.cpp
  unit/test_whole_body.cpp
  unit/test_world.cpp)
target_compile_definitions(porthos_unit_tests PRIVATE PORTHOS_MJCF_DIR="${PORTHOS_MJCF_DIR}"
                           PORTHOS_TEST_SCENES="${CMAKE_CURRENT_SOURCE_DIR}/scenes")
target_link_libraries(porthos_unit_tests PRIVATE porthos_server GTest::gtest_main)
# The planning library's internals with tests of their own (obb.hpp).
target_include_directories(porthos_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/planning/src)
# Every test has a timeout, so a hang fails in minutes. The tests that measure wall-clock time
# (the simulation loop's pacing, the job manager's watchdog) never run beside the API or sweep
# suites, which load both cores.
set(wall_clock_tests "SimLoop.*:JobManager.*")
gtest_discover_tests(porthos_unit_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${wall_clock_tests}"
                     PROPERTIES LABELS unit TIMEOUT 300)
gtest_discover_tests(porthos_unit_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${wall_clock_tests}"
                     PROPERTIES LABELS unit TIMEOUT 300 RESOURCE_LOCK porthos_servers)

# API contract and end-to-end tests: pytest against the real server binary on a free port.
add_test(NAME api_contract
  COMMAND /usr/bin/python3 -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/api
          --server=$<TARGET_FILE:porthos-server> --junitxml=${CMAKE_BINARY_DIR}/api-tests.xml)
# Sanitized builds run the suite several times slower (29.6 min under ASan + UBSan here).
if(PORTHOS_SANITIZE)
  set(api_timeout 7200)
else()
  set(api_timeout 1800)
endif()
set_tests_properties(api_contract PROPERTIES LABELS api TIMEOUT ${api_timeout}
                     RESOURCE_LOCK porthos_servers)

# Sweeps (scripts/sweep, docs/SWEEPS.md): the example locally with two servers, and as a Slurm job
# array on a one-node cluster the test brings up (skipped, with the reason, where slurmd cannot run).
add_test(NAME sweep
  COMMAND /usr/bin/python3 -m pytest -q -rs ${CMAKE_CURRENT_SOURCE_DIR}/sweep
          --server=$<TARGET_FILE:porthos-server> --junitxml=${CMAKE_BINARY_DIR}/sweep-tests.xml)
set_tests_properties(sweep PROPERTIES LABELS sweep TIMEOUT 600 RESOURCE_LOCK porthos_servers)
