#include "perception/voxel_box.hpp"

#include <bit>

namespace porthos::perception {

void VoxelBox::reset(const octomap::OcTreeKey& low, const octomap::OcTreeKey& high) {
  std::size_t cells = 1;
  for (int i = 0; i < 3; ++i) {
    low_[i] = low[i];
    size_[i] = high[i] >= low[i] ? high[i] - low[i] + 1 : 0;
    cells *= static_cast<std::size_t>(size_[i]);
  }
  cells_.assign(cells, 0);
  for (auto& keys : outside_) keys.clear();
}

bool VoxelBox::mark_outside(const octomap::OcTreeKey& key, std::uint8_t flag) {
  return outside_[std::countr_zero(flag)].insert(key).second;
}

bool VoxelBox::has(const octomap::OcTreeKey& key, std::uint8_t flag) const {
  const auto i = index(key);
  if (i < 0) return outside_[std::countr_zero(flag)].count(key) > 0;
  return (cells_[static_cast<std::size_t>(i)] & flag) != 0;
}

}  // namespace porthos::perception
