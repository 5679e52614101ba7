#include "perception/octomap_integrator.hpp"

#include <algorithm>
#include <array>
#include <chrono>

#include "perception/octree_update.hpp"
#include "perception/point_cloud.hpp"
#include "perception/voxel_ray.hpp"

namespace porthos::perception {

namespace {

constexpr std::uint8_t kEndPoint = 1;
constexpr std::uint8_t kFree = 2;
constexpr std::uint8_t kOccupied = 4;

struct KeyBounds {
  octomap::OcTreeKey low;
  octomap::OcTreeKey high;
};

// The voxel of every valid, non-robot pixel's end point, into `keys` (runs of one voxel once), and
// the box of keys they and the sensor span. Each point is the float point a cloud of the frame
// holds (depth_to_cloud), so the keys, and the map, are those OctoMap's own insertPointCloud makes
// of that cloud. Cloned for SSE4.1 (std::floor inlined to one instruction) with a baseline
// fallback; ~3x faster.
__attribute__((target_clones("sse4.1", "default"))) KeyBounds end_points(
    const KeyGrid& grid, const render::Frame& frame, const std::vector<std::uint8_t>& self_mask,
    const octomap::OcTreeKey& origin_key, std::vector<octomap::OcTreeKey>& keys,
    IntegrationResult& result) {
  keys.clear();
  std::array<int, 3> low{origin_key[0], origin_key[1], origin_key[2]};
  std::array<int, 3> high = low;
  // back_project's per-pixel divisions, once per column and row (the same doubles). Locals
  // (the camera copied) so that the compiler need not reload them after each push_back.
  const auto& k = frame.intrinsics;
  const int width = frame.width;
  // NOLINTNEXTLINE(performance-unnecessary-copy-initialization): the copy is the point
  const render::CameraPose camera = frame.camera;
  const float* depth = frame.depth.data();
  const std::uint8_t* mask = self_mask.empty() ? nullptr : self_mask.data();
  std::size_t filtered = 0;
  std::size_t points = 0;
  std::vector<double> column(static_cast<std::size_t>(width));
  for (int u = 0; u < width; ++u) column[u] = (u + 0.5 - k.cx) / k.fx;
  for (int v = 0; v < frame.height; ++v) {
    const double row = (v + 0.5 - k.cy) / k.fy;
    for (int u = 0; u < width; ++u) {
      const std::size_t index = static_cast<std::size_t>(v) * width + u;
      const float z = depth[index];
      if (!(z > 0.0f)) continue;
      if (mask != nullptr && mask[index]) {
        ++filtered;
        continue;
      }
      const auto p = camera_to_world(camera, {column[u] * z, row * z, z});
      const octomap::point3d point(static_cast<float>(p[0]), static_cast<float>(p[1]),
                                   static_cast<float>(p[2]));
      octomap::OcTreeKey key;
      if (!grid.key(point, key)) continue;
      ++points;
      // Neighbouring pixels mostly share a voxel: keep one of each run (the ray loop would skip
      // the repeats anyway).
      if (!keys.empty() && keys.back() == key) continue;
      for (int i = 0; i < 3; ++i) {
        low[i] = std::min<int>(low[i], key[i]);
        high[i] = std::max<int>(high[i], key[i]);
      }
      keys.push_back(key);
    }
  }
  result.points = points;
  result.self_filtered = filtered;
  KeyBounds bounds;
  for (int i = 0; i < 3; ++i) {
    bounds.low[i] = static_cast<octomap::key_type>(low[i]);
    bounds.high[i] = static_cast<octomap::key_type>(high[i]);
  }
  return bounds;
}

// The VoxelBox's bounds: the end points' with two voxels of margin (a ray may step one voxel
// past its end before it stops), but no further from the sensor than max_range (rays stop
// there: far end points, e.g. the floor's horizon with the Kinect model off, would otherwise
// size the box in gigabytes), and at most kMaxHalfWidth voxels each way. Keys outside the box
// still count, in VoxelBox's hash-set fallback.
KeyBounds box_bounds(KeyBounds bounds, const octomap::OcTreeKey& origin, const KeyGrid& grid,
                     double max_range) {
  constexpr int kMargin = 2;
  constexpr int kMaxHalfWidth = 200;  // 401^3 bytes = 64 MB at most
  int reach = kMaxHalfWidth;
  if (max_range >= 0.0) {
    reach = std::min(reach, static_cast<int>(std::ceil(max_range / grid.resolution)) + kMargin);
  }
  for (int i = 0; i < 3; ++i) {
    const int low = std::max({0, bounds.low[i] - kMargin, origin[i] - reach});
    const int high = std::min({0xFFFF, bounds.high[i] + kMargin, origin[i] + reach});
    bounds.low[i] = static_cast<octomap::key_type>(low);
    bounds.high[i] = static_cast<octomap::key_type>(high);
  }
  return bounds;
}

}  // namespace

IntegrationResult FrameIntegrator::integrate(octomap::OcTree& tree, const render::Frame& frame,
                                             const std::vector<std::uint8_t>& self_mask,
                                             const IntegratorOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  IntegrationResult result;
  const auto grid = KeyGrid::of(tree);
  const octomap::point3d origin(static_cast<float>(frame.camera.position[0]),
                                static_cast<float>(frame.camera.position[1]),
                                static_cast<float>(frame.camera.position[2]));
  octomap::OcTreeKey origin_key;
  if (!grid.key(origin, origin_key)) return result;
  const auto bounds = box_bounds(end_points(grid, frame, self_mask, origin_key, end_keys_, result),
                                 origin_key, grid, options.max_range);
  box_.reset(bounds.low, bounds.high);
  free_.clear();
  occupied_.clear();

  // OctoMap's computeDiscreteUpdate, step for step: one ray per distinct end-point voxel, to its
  // centre; end points beyond max_range only clear space up to it.
  const auto clear_along = [&](const octomap::point3d& end) {
    walk_ray(grid, origin, end, [&](const octomap::OcTreeKey& key) {
      if (box_.mark(key, kFree)) free_.push_back(key);
    });
  };
  for (const auto& end_key : end_keys_) {
    if (!box_.mark(end_key, kEndPoint)) continue;
    const octomap::point3d p(static_cast<float>(grid.centre(end_key[0])),
                             static_cast<float>(grid.centre(end_key[1])),
                             static_cast<float>(grid.centre(end_key[2])));
    if (options.max_range < 0.0 || (p - origin).norm() <= options.max_range) {
      clear_along(p);
      octomap::OcTreeKey key;
      if (grid.key(p, key) && box_.mark(key, kOccupied)) occupied_.push_back(key);
    } else {
      clear_along(origin + (p - origin).normalized() * static_cast<float>(options.max_range));
    }
  }
  // Occupied wins over free, as in OctoMap.
  std::erase_if(free_, [&](const octomap::OcTreeKey& key) { return box_.has(key, kOccupied); });

  update_nodes(tree, free_, false);
  update_nodes(tree, occupied_, true);
  tree.updateInnerOccupancy();
  result.free_cells = free_.size();
  result.occupied_cells = occupied_.size();
  result.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

IntegrationResult integrate_frame(octomap::OcTree& tree, const render::Frame& frame,
                                  const std::vector<std::uint8_t>& self_mask,
                                  const IntegratorOptions& options) {
  FrameIntegrator integrator;
  return integrator.integrate(tree, frame, self_mask, options);
}

}  // namespace porthos::perception
