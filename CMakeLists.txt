cmake_minimum_required(VERSION 3.22)
project(porthos VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_compile_options(-Wall -Wextra -Wpedantic)

# Sanitizer builds (scripts/sanitize.sh): PORTHOS_SANITIZE=address,undefined or thread.
set(PORTHOS_SANITIZE "" CACHE STRING "sanitizers to build with (address,undefined | thread)")
if(PORTHOS_SANITIZE)
  add_compile_options(-fsanitize=${PORTHOS_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${PORTHOS_SANITIZE})
endif()
# Fuzz targets (scripts/fuzz.sh, clang): the libraries get libFuzzer's coverage instrumentation.
option(PORTHOS_FUZZ "build the libFuzzer targets (clang)" OFF)
if(PORTHOS_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(cmake/Dependencies.cmake)
include(cmake/Embed.cmake)

# Where the server finds its MJCF scenes unless --mjcf-dir says otherwise.
set(PORTHOS_MJCF_DIR "${CMAKE_SOURCE_DIR}/mjcf" CACHE PATH "Directory holding porthos.xml and scenes/")

add_subdirectory(common)
add_subdirectory(api)
add_subdirectory(planning)
add_subdirectory(server)
add_subdirectory(bench)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(PORTHOS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
