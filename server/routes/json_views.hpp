#pragma once
// JSON renderings of the server's state for the API (shapes defined in api/openapi.yaml).

#include <nlohmann/json.hpp>

#include "model/scene.hpp"
#include "sim/snapshot.hpp"
#include "world/world_manager.hpp"

namespace porthos::routes {

nlohmann::json state_json(const sim::StateSnapshot& snapshot, const model::Scene& scene);
nlohmann::json robot_json(const model::Scene& scene);
nlohmann::json control_json(const sim::StateSnapshot& snapshot);
nlohmann::json pose2d_json(const planning::Pose2D& pose);
nlohmann::json world_json(const world::WorldDescription& world);

}  // namespace porthos::routes
