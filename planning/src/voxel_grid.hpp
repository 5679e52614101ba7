#pragma once
// The OctoMap's occupied leaves as a dense bit grid at its finest resolution: a robot part's
// bounding box indexes straight into it, and only the occupied cells inside get a narrow-phase
// test (as boxes, like FCL's own OcTree collision). About 4x faster than the tree traversal.
// The bits are kept in bricks of 4 x 4 x 4 cells, one 64-bit word each, so empty space is skipped
// a brick at a time; a cell is handed to FCL only when a box around the part may touch it.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <fcl/narrowphase/collision_object.h>
#include <Eigen/Geometry>

#include "obb.hpp"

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
  // The same for a part within `range` (world bounds), held by `bound` when given; `exact` gives
  // its FCL object, asked for only when a cell may touch it.
  bool collides(const fcl::AABBd& range, const Obb* bound,
                const std::function<const fcl::CollisionObjectd&()>& exact,
                fcl::CollisionObjectd& cell) const;
  // m: FCL's distance from `part` (held by `bound`) to the nearest occupied cell, when one is
  // nearer than `cap`; infinity otherwise. Cells are tried nearest bound first.
  double distance(const fcl::CollisionObjectd& part, const Obb& bound, fcl::CollisionObjectd& cell,
                  double cap) const;
  // m: a lower bound on the distance from `box` to the occupied cells, at most `cap`.
  double gap(const Obb& box, double cap) const;

 private:
  static constexpr int kBrick = 4;  // cells per brick edge: 4^3 = 64 bits
  std::size_t brick(int bx, int by, int bz) const {
    return (static_cast<std::size_t>(bz) * bricks_[1] + by) * bricks_[0] + bx;
  }
  static int bit(int x, int y, int z) { return (x & 3) | (y & 3) << 2 | (z & 3) << 4; }
  void set(int x, int y, int z);
  // Calls visit(cell centre) for each occupied cell meeting the world box [low, high] until it
  // returns true; true when one did.
  template <class Visit>
  bool any_occupied(const Eigen::Vector3d& low, const Eigen::Vector3d& high, Visit&& visit) const;
  Obb cell_box(const Eigen::Vector3d& centre) const;

  double resolution_ = 0.0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  int dims_[3] = {0, 0, 0};          // cells
  int bricks_[3] = {0, 0, 0};        // bricks
  std::vector<std::uint64_t> bits_;  // a word per brick
};

}  // namespace porthos::planning
