#include "perception/octomap_integrator.hpp"

#include <chrono>

#include "perception/point_cloud.hpp"

namespace porthos::perception {

IntegrationResult integrate_frame(octomap::OcTree& tree, const render::Frame& frame,
                                  const std::vector<std::uint8_t>& self_mask,
                                  const IntegratorOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  IntegrationResult result;
  octomap::Pointcloud cloud;
  cloud.reserve(frame.depth.size());
  for (int v = 0; v < frame.height; ++v) {
    for (int u = 0; u < frame.width; ++u) {
      const std::size_t index = static_cast<std::size_t>(v) * frame.width + u;
      const float z = frame.depth[index];
      if (!(z > 0.0f)) continue;
      if (!self_mask.empty() && self_mask[index]) {
        ++result.self_filtered;
        continue;
      }
      const auto p = camera_to_world(frame.camera, back_project(frame.intrinsics, u, v, z));
      cloud.push_back(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]));
    }
  }
  result.points = cloud.size();

  const octomap::point3d origin(static_cast<float>(frame.camera.position[0]),
                                static_cast<float>(frame.camera.position[1]),
                                static_cast<float>(frame.camera.position[2]));
  octomap::KeySet free_cells;
  octomap::KeySet occupied_cells;
  tree.computeDiscreteUpdate(cloud, origin, free_cells, occupied_cells, options.max_range);
  for (const auto& key : free_cells) tree.updateNode(key, false, true);
  for (const auto& key : occupied_cells) tree.updateNode(key, true, true);
  tree.updateInnerOccupancy();
  result.free_cells = free_cells.size();
  result.occupied_cells = occupied_cells.size();
  result.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace porthos::perception
