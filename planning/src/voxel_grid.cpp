#include "voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <utility>

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

namespace porthos::planning {

VoxelGrid::VoxelGrid(const octomap::OcTree& tree) : resolution_(tree.getResolution()) {
  bool any = false;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e9);
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    const double half = it.getSize() / 2;
    lo = lo.cwiseMin(c - Eigen::Vector3d::Constant(half));
    hi = hi.cwiseMax(c + Eigen::Vector3d::Constant(half));
    any = true;
  }
  if (!any) return;
  origin_ = lo;
  for (int k = 0; k < 3; ++k)
    dims_[k] = static_cast<int>(std::lround((hi[k] - lo[k]) / resolution_));
  for (int k = 0; k < 3; ++k) bricks_[k] = (dims_[k] + kBrick - 1) / kBrick;
  bits_.assign(static_cast<std::size_t>(bricks_[0]) * bricks_[1] * bricks_[2], 0);
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const int n = static_cast<int>(std::lround(it.getSize() / resolution_));
    const Eigen::Vector3d corner = Eigen::Vector3d(it.getX(), it.getY(), it.getZ()) -
                                   Eigen::Vector3d::Constant(it.getSize() / 2);
    int base[3];
    for (int k = 0; k < 3; ++k)
      base[k] = static_cast<int>(std::lround((corner[k] - origin_[k]) / resolution_));
    for (int x = 0; x < n; ++x)
      for (int y = 0; y < n; ++y)
        for (int z = 0; z < n; ++z) set(base[0] + x, base[1] + y, base[2] + z);
  }
}

std::shared_ptr<const VoxelGrid> VoxelGrid::of(const std::shared_ptr<const octomap::OcTree>& tree) {
  static std::mutex mutex;
  static std::vector<
      std::pair<std::weak_ptr<const octomap::OcTree>, std::shared_ptr<const VoxelGrid>>>
      built;
  std::lock_guard lock(mutex);
  std::erase_if(built, [](const auto& entry) { return entry.first.expired(); });
  for (const auto& [weak, grid] : built) {
    if (weak.lock() == tree) return grid;
  }
  auto grid = std::make_shared<const VoxelGrid>(*tree);
  built.emplace_back(tree, grid);
  return grid;
}

std::unique_ptr<fcl::CollisionObjectd> VoxelGrid::make_cell() const {
  return std::make_unique<fcl::CollisionObjectd>(
      std::make_shared<fcl::Boxd>(resolution_, resolution_, resolution_));
}

void VoxelGrid::set(int x, int y, int z) {
  if (x < 0 || y < 0 || z < 0 || x >= dims_[0] || y >= dims_[1] || z >= dims_[2]) return;
  bits_[brick(x / kBrick, y / kBrick, z / kBrick)] |= std::uint64_t{1} << bit(x, y, z);
}

bool VoxelGrid::collides(const fcl::CollisionObjectd& part, fcl::CollisionObjectd& cell) const {
  return collides(
      part.getAABB(), nullptr, [&part]() -> const fcl::CollisionObjectd& { return part; }, cell);
}

template <class Visit>
bool VoxelGrid::any_occupied(const Eigen::Vector3d& low, const Eigen::Vector3d& high,
                             Visit&& visit) const {
  if (bits_.empty()) return false;
  int lo[3];
  int hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::max(0, static_cast<int>(std::floor((low[k] - origin_[k]) / resolution_)));
    hi[k] =
        std::min(dims_[k] - 1, static_cast<int>(std::floor((high[k] - origin_[k]) / resolution_)));
    if (lo[k] > hi[k]) return false;
  }
  for (int bz = lo[2] / kBrick; bz <= hi[2] / kBrick; ++bz) {
    for (int by = lo[1] / kBrick; by <= hi[1] / kBrick; ++by) {
      for (int bx = lo[0] / kBrick; bx <= hi[0] / kBrick; ++bx) {
        const std::uint64_t word = bits_[brick(bx, by, bz)];
        if (word == 0) continue;  // 64 empty cells
        for (int z = std::max(lo[2], bz * kBrick); z <= std::min(hi[2], bz * kBrick + 3); ++z) {
          for (int y = std::max(lo[1], by * kBrick); y <= std::min(hi[1], by * kBrick + 3); ++y) {
            for (int x = std::max(lo[0], bx * kBrick); x <= std::min(hi[0], bx * kBrick + 3); ++x) {
              if (((word >> bit(x, y, z)) & 1) == 0) continue;
              if (visit(origin_ + resolution_ * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5))) {
                return true;
              }
            }
          }
        }
      }
    }
  }
  return false;
}

Obb VoxelGrid::cell_box(const Eigen::Vector3d& centre) const {
  return {centre, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(resolution_ / 2)};
}

bool VoxelGrid::collides(const fcl::AABBd& box, const Obb* bound,
                         const std::function<const fcl::CollisionObjectd&()>& exact,
                         fcl::CollisionObjectd& cell) const {
  fcl::CollisionRequestd request;
  const double cell_radius = resolution_ * std::sqrt(3.0) / 2;  // the sphere around a cell
  return any_occupied(box.min_, box.max_, [&](const Eigen::Vector3d& centre) {
    if (bound != nullptr &&
        (point_apart(*bound, centre, cell_radius) || apart(*bound, cell_box(centre)))) {
      return false;
    }
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = centre;
    cell.setTransform(t);
    fcl::CollisionResultd result;
    return fcl::collide(&exact(), &cell, request, result) > 0;
  });
}

double VoxelGrid::distance(const fcl::CollisionObjectd& part, const Obb& bound,
                           fcl::CollisionObjectd& cell, double cap) const {
  const double infinity = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d reach = aabb_half(bound) + Eigen::Vector3d::Constant(cap);
  const double cell_radius = resolution_ * std::sqrt(3.0) / 2;
  std::vector<std::pair<double, Eigen::Vector3d>> near;  // (lower bound, cell centre)
  any_occupied(bound.center - reach, bound.center + reach, [&](const Eigen::Vector3d& centre) {
    // A cheap bound first (the cell's sphere to the box); the boxes' gap later.
    const Eigen::Vector3d local = bound.axes.transpose() * (centre - bound.center);
    const double lower = (local.cwiseAbs() - bound.half).cwiseMax(0.0).norm() - cell_radius;
    if (lower < cap) near.emplace_back(std::max(0.0, lower), centre);
    return false;
  });
  std::sort(near.begin(), near.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  double best = infinity;
  fcl::DistanceRequestd request;
  for (const auto& [lower, centre] : near) {
    if (lower >= best) break;  // no farther cell can be nearer
    if (box_gap(bound, cell_box(centre)) >= best) continue;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = centre;
    cell.setTransform(t);
    fcl::DistanceResultd result;
    best = std::min(best, fcl::distance(&part, &cell, request, result));
    if (best <= 0.0) break;
  }
  return best < cap ? best : infinity;
}

double VoxelGrid::gap(const Obb& box, double cap) const {
  // Cells outside the box's bounds grown by `cap` are farther than `cap`.
  const Eigen::Vector3d reach = aabb_half(box) + Eigen::Vector3d::Constant(cap);
  const double cell_radius = resolution_ * std::sqrt(3.0) / 2;
  double best = cap;
  const bool touches =
      any_occupied(box.center - reach, box.center + reach, [&](const Eigen::Vector3d& centre) {
        if (point_apart(box, centre, cell_radius + best)) return false;  // no nearer
        best = std::min(best, box_gap(box, cell_box(centre)));
        return best <= 0.0;
      });
  return touches ? 0.0 : best;
}

}  // namespace porthos::planning
