#pragma once
// Integration of one depth frame into an OctoMap with OctoMap's log-odds update and clamping.
//
// Every valid, non-robot pixel's end point marks its voxel occupied; a ray from the sensor to the
// centre of every distinct end-point voxel marks the voxels it crosses free (OctoMap's discrete
// update: no information about which voxels were hit is lost). End points beyond max_range only
// clear space up to max_range. Updates are lazy, with one inner-node update per frame. The map is
// exactly the one OctoMap's insertPointCloud (discretize, lazy) makes of the frame's cloud, but
// the key sets live in a dense VoxelBox and the rays are walked inline (voxel_ray.hpp), without
// a hash set or an allocation per voxel.

#include <cstdint>
#include <vector>

#include <octomap/OcTree.h>

#include "perception/voxel_box.hpp"

#include "render/frame.hpp"

namespace porthos::perception {

struct IntegratorOptions {
  double max_range = 4.0;  // m; beyond it a point only clears space
};

struct IntegrationResult {
  std::size_t points = 0;          // valid pixels used
  std::size_t self_filtered = 0;   // pixels dropped as the robot
  std::size_t occupied_cells = 0;  // distinct voxels hit
  std::size_t free_cells = 0;      // distinct voxels cleared
  double milliseconds = 0.0;
};

// Integrates frames, keeping its scratch memory (~4 MB per full frame) from one to the next.
// One thread at a time.
class FrameIntegrator {
 public:
  IntegrationResult integrate(octomap::OcTree& tree, const render::Frame& frame,
                              const std::vector<std::uint8_t>& self_mask,
                              const IntegratorOptions& options);

 private:
  VoxelBox box_;                              // end-point, free and occupied flags per voxel
  std::vector<octomap::OcTreeKey> end_keys_;  // per valid pixel, its end point's voxel
  std::vector<octomap::OcTreeKey> free_;      // distinct voxels cleared
  std::vector<octomap::OcTreeKey> occupied_;  // distinct voxels hit
};

// One frame with fresh scratch memory (tests, one-off use).
IntegrationResult integrate_frame(octomap::OcTree& tree, const render::Frame& frame,
                                  const std::vector<std::uint8_t>& self_mask,
                                  const IntegratorOptions& options);

}  // namespace porthos::perception
