# Benchmarks print figures (ratios against a baseline measured in the same run); they are not tests.
add_executable(porthos-bench-sim bench_sim.cpp)
target_compile_definitions(porthos-bench-sim PRIVATE PORTHOS_MJCF_DIR="${PORTHOS_MJCF_DIR}")
target_link_libraries(porthos-bench-sim PRIVATE porthos_server)

add_executable(porthos-bench-http bench_http.cpp)
target_link_libraries(porthos-bench-http PRIVATE Boost::headers nlohmann_json::nlohmann_json
                      Threads::Threads)

add_executable(porthos-bench-http-floor http_floor_server.cpp)
target_link_libraries(porthos-bench-http-floor PRIVATE Boost::headers Threads::Threads)

add_executable(porthos-bench-perception bench_perception.cpp)
target_compile_definitions(porthos-bench-perception PRIVATE PORTHOS_MJCF_DIR="${PORTHOS_MJCF_DIR}")
target_link_libraries(porthos-bench-perception PRIVATE porthos_server)

add_executable(porthos-bench-arm-planning bench_arm_planning.cpp)
target_compile_definitions(porthos-bench-arm-planning PRIVATE PORTHOS_MJCF_DIR="${PORTHOS_MJCF_DIR}")
target_link_libraries(porthos-bench-arm-planning PRIVATE porthos_server)

add_executable(porthos-bench-base-planning bench_base_planning.cpp)
target_compile_definitions(porthos-bench-base-planning PRIVATE PORTHOS_MJCF_DIR="${PORTHOS_MJCF_DIR}")
target_link_libraries(porthos-bench-base-planning PRIVATE porthos_server)

add_executable(porthos-bench-plan-quality bench_plan_quality.cpp)
target_compile_definitions(porthos-bench-plan-quality PRIVATE PORTHOS_MJCF_DIR="${PORTHOS_MJCF_DIR}")
target_link_libraries(porthos-bench-plan-quality PRIVATE porthos_server)

add_executable(porthos-bench-whole-body bench_whole_body.cpp)
target_compile_definitions(porthos-bench-whole-body PRIVATE PORTHOS_MJCF_DIR="${PORTHOS_MJCF_DIR}")
target_link_libraries(porthos-bench-whole-body PRIVATE porthos_server)
