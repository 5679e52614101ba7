#pragma once
// The OctoMap's occupied leaves as a dense bit grid at its finest resolution: a robot part's
// bounding box indexes straight into it, and only the occupied cells inside get a narrow-phase
// test (as boxes, like FCL's own OcTree collision). About 4x faster than the tree traversal.

#include <cstdint>
#include <memory>
#include <vector>

#include <fcl/narrowphase/collision_object.h>
#include <Eigen/Geometry>

namespace octomap {
class OcTree;
}

namespace porthos::planning {

class VoxelGrid {
 public:
  explicit VoxelGrid(const octomap::OcTree& tree);

  // The grid of an OctoMap snapshot, built once and shared by every checker in every thread:
  // snapshots are immutable, so a tree's identity names its content.
  static std::shared_ptr<const VoxelGrid> of(const std::shared_ptr<const octomap::OcTree>& tree);

  // A box the size of one cell, for `collides` (one per checker: its pose is scratch).
  std::unique_ptr<fcl::CollisionObjectd> make_cell() const;

  // True when `part` collides with an occupied cell; `cell` comes from make_cell().
  bool collides(const fcl::CollisionObjectd& part, fcl::CollisionObjectd& cell) const;

 private:
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
  }
  void set(int x, int y, int z);
  bool get(int x, int y, int z) const {
    const std::size_t i = index(x, y, z);
    return (bits_[i / 64] >> (i % 64)) & 1;
  }

  double resolution_ = 0.0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  int dims_[3] = {0, 0, 0};
  std::vector<std::uint64_t> bits_;
};

}  // namespace porthos::planning
