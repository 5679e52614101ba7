#pragma once
// OctoMap's key arithmetic and ray walk, inline. `KeyGrid::key` is OcTree::coordToKeyChecked and
// `walk_ray` visits exactly the voxels OcTree::computeRayKeys returns, in its order and with its
// arithmetic (Amanatides & Woo's 3-D DDA, with OctoMap's float direction and double steps), but
// without a call per coordinate or a ray buffer: the integrator walks ~350k voxels per frame.
// tests/unit/test_octomap_fast.cpp checks both against OctoMap on random rays, and
// test_perception.cpp the whole map against insertPointCloud on Kinect frames.

#include <cmath>
#include <cstddef>  // OcTreeKey.h uses size_t without including it
#include <limits>

#include <octomap/OcTree.h>

namespace porthos::perception {

struct KeyGrid {
  double resolution = 0.0;  // m, the tree's leaf size
  double factor = 0.0;      // 1 / resolution, as the tree computes it
  int max_value = 0;        // the key of coordinate 0

  static KeyGrid of(const octomap::OcTree& tree) {
    return {tree.getResolution(), 1.0 / tree.getResolution(),
            1 << (static_cast<int>(tree.getTreeDepth()) - 1)};
  }

  // std::floor is a libm call in the x86-64 baseline build, one instruction in a caller built for
  // SSE4.1 (the per-pixel loop is: target_clones).
  bool key(double coordinate, octomap::key_type& key) const {
    const int scaled = static_cast<int>(std::floor(factor * coordinate)) + max_value;
    if (scaled < 0 || scaled >= 2 * max_value) return false;
    key = static_cast<octomap::key_type>(scaled);
    return true;
  }
  bool key(const octomap::point3d& p, octomap::OcTreeKey& out) const {
    return key(p.x(), out[0]) && key(p.y(), out[1]) && key(p.z(), out[2]);
  }
  double centre(octomap::key_type key) const {
    return (static_cast<double>(static_cast<int>(key) - max_value) + 0.5) * resolution;
  }
};

// Calls visit(key) for each voxel of computeRayKeys(origin, end); false when an end is outside
// the tree (computeRayKeys's false).
template <typename Visit>
bool walk_ray(const KeyGrid& grid, const octomap::point3d& origin, const octomap::point3d& end,
              Visit&& visit) {
  octomap::OcTreeKey key;
  octomap::OcTreeKey end_key;
  if (!grid.key(origin, key) || !grid.key(end, end_key)) return false;
  if (key == end_key) return true;
  visit(key);
  octomap::point3d direction = end - origin;
  const auto length = static_cast<float>(direction.norm());
  direction /= length;
  int step[3];
  double t_max[3];
  double t_delta[3];
  for (int i = 0; i < 3; ++i) {
    step[i] = direction(i) > 0.0f ? 1 : (direction(i) < 0.0f ? -1 : 0);
    if (step[i] != 0) {
      double border = grid.centre(key[i]);
      border += static_cast<float>(step[i] * grid.resolution * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = grid.resolution / std::fabs(direction(i));
    } else {
      t_max[i] = std::numeric_limits<double>::max();
      t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  // The walk in locals, with the axis chosen by selects, not branches: which axis steps next is
  // as good as random, and a mispredicted branch per voxel cost more than the step itself.
  int k0 = key[0];
  int k1 = key[1];
  int k2 = key[2];
  const int e0 = end_key[0];
  const int e1 = end_key[1];
  const int e2 = end_key[2];
  double t0 = t_max[0];
  double t1 = t_max[1];
  double t2 = t_max[2];
  while (true) {
    // computeRayKeys's choice: x if strictly first, else y if strictly before z, else z.
    const bool x = (t0 < t1) & (t0 < t2);
    const bool y = !(t0 < t1) & (t1 < t2);
    const bool z = !x & !y;
    k0 = (k0 + (x ? step[0] : 0)) & 0xFFFF;  // key_type arithmetic wraps at 16 bits
    k1 = (k1 + (y ? step[1] : 0)) & 0xFFFF;
    k2 = (k2 + (z ? step[2] : 0)) & 0xFFFF;
    t0 += x ? t_delta[0] : 0.0;
    t1 += y ? t_delta[1] : 0.0;
    t2 += z ? t_delta[2] : 0.0;
    if ((k0 == e0) & (k1 == e1) & (k2 == e2)) return true;
    // Past the end without meeting its voxel (rounding): stop, as computeRayKeys does.
    if (std::min(std::min(t0, t1), t2) > length) return true;
    visit(octomap::OcTreeKey(static_cast<octomap::key_type>(k0), static_cast<octomap::key_type>(k1),
                             static_cast<octomap::key_type>(k2)));
  }
}

}  // namespace porthos::perception
