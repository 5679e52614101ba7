#pragma once
// Per-voxel flags over the box of keys one frame can touch: the sets OctoMap's discrete update
// keeps in hash sets (end points, free and occupied keys), as one byte per voxel. Marking a voxel
// is an index and a byte test, not a hash and an allocation. Keys outside the box (a ray's last
// step can overshoot its end voxel by one) fall back to a hash set, so the sets stay exact.

#include <array>
#include <cstddef>  // OcTreeKey.h uses size_t without including it
#include <cstdint>
#include <vector>

#include <octomap/OcTreeKey.h>

namespace porthos::perception {

class VoxelBox {
 public:
  // Clears every flag and covers the keys from `low` to `high` (inclusive) in each axis. The
  // memory is kept from frame to frame: fresh pages would cost a fault each.
  void reset(const octomap::OcTreeKey& low, const octomap::OcTreeKey& high);

  // Sets `flag` on the voxel; true when it was not set before. Inline: it runs once per ray step.
  bool mark(const octomap::OcTreeKey& key, std::uint8_t flag) {
    const auto i = index(key);
    if (i < 0) return mark_outside(key, flag);
    auto& cell = cells_[static_cast<std::size_t>(i)];
    if (cell & flag) return false;
    cell |= flag;
    return true;
  }
  bool has(const octomap::OcTreeKey& key, std::uint8_t flag) const;

 private:
  // Index into cells_, or -1 outside the box.
  std::int64_t index(const octomap::OcTreeKey& key) const {
    const int x = key[0] - low_[0];
    const int y = key[1] - low_[1];
    const int z = key[2] - low_[2];
    // One unsigned compare per axis also rejects negatives.
    if (static_cast<unsigned>(x) >= static_cast<unsigned>(size_[0]) ||
        static_cast<unsigned>(y) >= static_cast<unsigned>(size_[1]) ||
        static_cast<unsigned>(z) >= static_cast<unsigned>(size_[2])) {
      return -1;
    }
    return (static_cast<std::int64_t>(z) * size_[1] + y) * size_[0] + x;
  }
  bool mark_outside(const octomap::OcTreeKey& key, std::uint8_t flag);

  std::array<int, 3> low_{};
  std::array<int, 3> size_{};
  std::vector<std::uint8_t> cells_;         // flags per voxel, x fastest
  std::array<octomap::KeySet, 8> outside_;  // per flag bit, keys outside the box
};

}  // namespace porthos::perception
