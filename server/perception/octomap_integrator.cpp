#include "perception/octomap_integrator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_set>

#include "perception/point_cloud.hpp"

namespace porthos::perception {

namespace {

// Marks for the cells of one frame, dense over the frame's key bounding box.
class CellMarks {
 public:
  static constexpr std::uint8_t kFree = 1;
  static constexpr std::uint8_t kOccupied = 2;
  static constexpr std::size_t kMaxDenseCells = std::size_t{1} << 26;  // 64 Mi cells, 64 MiB

  CellMarks(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi) : lo_(lo) {
    for (int i = 0; i < 3; ++i) dims_[i] = static_cast<std::size_t>(hi[i] - lo[i]) + 1;
    const std::size_t cells = dims_[0] * dims_[1] * dims_[2];
    dense_ = cells <= kMaxDenseCells;
    if (dense_) marks_.assign(cells, 0);
  }

  // Sets `flag` on the cell; true when the cell did not have it.
  bool mark(const octomap::OcTreeKey& key, std::uint8_t flag) {
    if (!dense_) {
      auto& set = flag == kFree ? sparse_free_ : sparse_occupied_;
      return set.insert(key).second;
    }
    std::uint8_t& m = marks_[index(key)];
    if (m & flag) return false;
    m |= flag;
    return true;
  }

  bool has(const octomap::OcTreeKey& key, std::uint8_t flag) const {
    if (!dense_) {
      const auto& set = flag == kFree ? sparse_free_ : sparse_occupied_;
      return set.count(key) != 0;
    }
    return (marks_[index(key)] & flag) != 0;
  }

 private:
  std::size_t index(const octomap::OcTreeKey& key) const {
    return (static_cast<std::size_t>(key[2] - lo_[2]) * dims_[1] + (key[1] - lo_[1])) * dims_[0] +
           (key[0] - lo_[0]);
  }

  octomap::OcTreeKey lo_;
  std::size_t dims_[3]{};
  bool dense_ = true;
  std::vector<std::uint8_t> marks_;
  octomap::KeySet sparse_free_;
  octomap::KeySet sparse_occupied_;
};

}  // namespace

IntegrationResult integrate_frame(octomap::OcTree& tree, const render::Frame& frame,
                                  const std::vector<std::uint8_t>& self_mask,
                                  const IntegratorOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  IntegrationResult result;
  const octomap::point3d origin(static_cast<float>(frame.camera.position[0]),
                                static_cast<float>(frame.camera.position[1]),
                                static_cast<float>(frame.camera.position[2]));
  octomap::OcTreeKey origin_key;
  if (!tree.coordToKeyChecked(origin, origin_key)) return result;

  // 1. End points: hits (within range) and range-limited clearing ends, as keys.
  std::vector<octomap::OcTreeKey> hits;
  std::vector<octomap::OcTreeKey> clear_ends;
  hits.reserve(frame.depth.size());
  octomap::OcTreeKey lo = origin_key;
  octomap::OcTreeKey hi = origin_key;
  const auto extend = [&](const octomap::OcTreeKey& key) {
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], key[i]);
      hi[i] = std::max(hi[i], key[i]);
    }
  };
  for (int v = 0; v < frame.height; ++v) {
    for (int u = 0; u < frame.width; ++u) {
      const std::size_t index = static_cast<std::size_t>(v) * frame.width + u;
      const float z = frame.depth[index];
      if (!(z > 0.0f)) continue;
      if (!self_mask.empty() && self_mask[index]) {
        ++result.self_filtered;
        continue;
      }
      ++result.points;
      const auto p = camera_to_world(frame.camera, back_project(frame.intrinsics, u, v, z));
      octomap::point3d end(static_cast<float>(p[0]), static_cast<float>(p[1]),
                           static_cast<float>(p[2]));
      const double range = (end - origin).norm();
      const bool hit = range <= options.max_range;
      if (!hit) end = origin + (end - origin) * static_cast<float>(options.max_range / range);
      octomap::OcTreeKey key;
      if (!tree.coordToKeyChecked(end, key)) continue;
      (hit ? hits : clear_ends).push_back(key);
      extend(key);
    }
  }

  // 2. Distinct hit cells, then rays to each distinct end cell's centre.
  CellMarks marks(lo, hi);
  std::vector<octomap::OcTreeKey> occupied;
  for (const auto& key : hits) {
    if (marks.mark(key, CellMarks::kOccupied)) occupied.push_back(key);
  }
  std::vector<octomap::OcTreeKey> cleared;
  octomap::KeyRay ray;
  const auto cast = [&](const octomap::OcTreeKey& end) {
    if (!tree.computeRayKeys(origin, tree.keyToCoord(end), ray)) return;
    for (const auto& key : ray) {
      if (marks.mark(key, CellMarks::kFree)) cleared.push_back(key);
    }
  };
  for (const auto& key : occupied) cast(key);
  std::vector<octomap::OcTreeKey> clear_targets;
  for (const auto& key : clear_ends) {
    // A clearing end's own cell is free too; rays to it are cast once per distinct cell.
    if (!marks.has(key, CellMarks::kOccupied) && marks.mark(key, CellMarks::kFree)) {
      cleared.push_back(key);
      clear_targets.push_back(key);
    }
  }
  for (const auto& key : clear_targets) cast(key);

  // 3. Log-odds updates (lazy), then the inner nodes once.
  for (const auto& key : cleared) {
    if (marks.has(key, CellMarks::kOccupied)) continue;
    tree.updateNode(key, false, true);
    ++result.free_cells;
  }
  for (const auto& key : occupied) tree.updateNode(key, true, true);
  result.occupied_cells = occupied.size();
  tree.updateInnerOccupancy();
  result.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace porthos::perception
