#include "perception/octree_update.hpp"

#include <algorithm>
#include <array>
#include <bit>

namespace porthos::perception {

namespace {

constexpr int kDepth = 16;  // OcTree's fixed depth

// How many levels, from the root, `a` and `b` share: the levels above their highest differing
// key bit.
int shared_levels(const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
  const unsigned diff = static_cast<unsigned>((a[0] ^ b[0]) | (a[1] ^ b[1]) | (a[2] ^ b[2]));
  return kDepth - std::bit_width(diff);
}

}  // namespace

void update_nodes(octomap::OcTree& tree, const std::vector<octomap::OcTreeKey>& keys,
                  bool occupied) {
  if (keys.empty()) return;
  if (tree.getRoot() == nullptr || tree.isChangeDetectionEnabled() ||
      tree.getTreeDepth() != kDepth) {
    // The root is protected (only updateNode can create it); change detection is not ours to
    // keep. Both are rare: the plain updateNode.
    for (const auto& key : keys) tree.updateNode(key, occupied, true);
    return;
  }
  const float update = occupied ? tree.getProbHitLog() : tree.getProbMissLog();
  const float low = tree.getClampingThresMinLog();
  const float high = tree.getClampingThresMaxLog();
  // updateNode's early exit: the node is clamped in the update's direction already.
  const auto saturated = [&](const octomap::OcTreeNode* node) {
    return (update >= 0 && node->getLogOdds() >= high) ||
           (update <= 0 && node->getLogOdds() <= low);
  };
  std::array<octomap::OcTreeNode*, kDepth + 1> path{};  // path[l]: the node at level l
  path[0] = tree.getRoot();
  int valid = 0;  // path[0..valid] hold the previous key's nodes
  const octomap::OcTreeKey* previous = nullptr;
  for (const auto& key : keys) {
    int level = previous != nullptr ? std::min(valid, shared_levels(key, *previous)) : 0;
    previous = &key;
    bool just_created = false;  // path[level] was created by this key's descent
    for (; level < kDepth; ++level) {
      octomap::OcTreeNode* node = path[level];
      const unsigned child = octomap::computeChildIdx(key, kDepth - 1 - level);
      if (!tree.nodeChildExists(node, child)) {
        if (!tree.nodeHasChildren(node) && !just_created) {
          if (saturated(node)) break;  // a pruned leaf that would not change
          tree.expandNode(node);
          just_created = false;
        } else {
          tree.createNodeChild(node, child);
          just_created = true;
        }
      } else {
        just_created = false;
      }
      path[level + 1] = tree.getNodeChild(node, child);
    }
    valid = level;
    if (level == kDepth && (just_created || !saturated(path[kDepth]))) {
      tree.updateNodeLogOdds(path[kDepth], update);
    }
  }
}

}  // namespace porthos::perception
