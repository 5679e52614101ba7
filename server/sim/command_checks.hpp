#pragma once
// Checks of commands against the robot's limits (422 on failure), run on the caller's thread
// before a command is queued, so bad input never reaches the simulation.

#include "porthos/api/requests.hpp"
#include "sim/scene.hpp"

namespace porthos::sim {

void check_command(const Scene& scene, const api::BaseVelocityRequest& request);
void check_command(const Scene& scene, const api::ArmJointsRequest& request);
void check_command(const Scene& scene, const api::GripperRequest& request);
void check_command(const Scene& scene, const api::ResetRequest& request);
void check_command(const Scene& scene, const api::RateRequest& request);
void check_command(const Scene& scene, const api::StepRequest& request);

constexpr double kMaxBaseCommandDuration = 3600.0;  // s
constexpr std::int64_t kMaxStepsPerRequest = 1000000;
constexpr double kMaxRealTimeFactor = 1000.0;

}  // namespace porthos::sim
