#pragma once
// OcTree::updateNode(key, occupied, lazy_eval = true) for a run of keys, with the same tree as
// a result, node for node. Each key's descent starts at the deepest node it shares with the
// previous key (neighbouring voxels share most of their 16 levels), and one descent does the
// work of updateNode's two (its early-exit search, then the update).

#include <cstddef>  // OcTreeKey.h uses size_t without including it
#include <vector>

#include <octomap/OcTree.h>

namespace porthos::perception {

void update_nodes(octomap::OcTree& tree, const std::vector<octomap::OcTreeKey>& keys,
                  bool occupied);

}  // namespace porthos::perception
