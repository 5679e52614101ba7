#pragma once
// JSON renderings of the server's state for the API (shapes defined in api/openapi.yaml).

#include <nlohmann/json.hpp>

#include "sim/scene.hpp"
#include "sim/snapshot.hpp"

namespace porthos::routes {

nlohmann::json state_json(const sim::StateSnapshot& snapshot, const sim::Scene& scene);
nlohmann::json robot_json(const sim::Scene& scene);
nlohmann::json pose2d_json(const planning::Pose2D& pose);

}  // namespace porthos::routes
