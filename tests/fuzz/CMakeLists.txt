# libFuzzer targets (clang only: configure with -DPORTHOS_FUZZ=ON, see scripts/fuzz.sh). Each is
# built with -fsanitize=fuzzer; the libraries they link are instrumented too (fuzzer-no-link).
foreach(target json_bodies targets_and_queries http scene_text urdf)
  add_executable(porthos-fuzz-${target} fuzz_${target}.cpp)
  target_compile_options(porthos-fuzz-${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(porthos-fuzz-${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(porthos-fuzz-json_bodies PRIVATE porthos_api)
target_link_libraries(porthos-fuzz-targets_and_queries PRIVATE porthos_http)
target_link_libraries(porthos-fuzz-http PRIVATE porthos_http)
target_link_libraries(porthos-fuzz-scene_text PRIVATE porthos_world)
target_link_libraries(porthos-fuzz-urdf PRIVATE porthos_planning porthos_api)
