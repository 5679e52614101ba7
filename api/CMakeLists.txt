# porthos_api: request types, their strict JSON parsing and the error model of api/openapi.yaml.
add_library(porthos_api
  src/base_requests.cpp
  src/error.cpp
  src/job_fields.cpp
  src/json_input.cpp
  src/perception_requests.cpp
  src/planning_requests.cpp
  src/query_input.cpp
  src/requests.cpp
  src/scene_requests.cpp
  src/task_requests.cpp)
target_include_directories(porthos_api PUBLIC include)
target_link_libraries(porthos_api PUBLIC porthos_common nlohmann_json::nlohmann_json)
porthos_embed(porthos_api ${CMAKE_CURRENT_SOURCE_DIR}/openapi.yaml openapi_yaml)
