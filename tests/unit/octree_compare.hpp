#pragma once
// Tree equality for the OctoMap tests: the integrator must make exactly the tree OctoMap makes.

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

namespace porthos::test {

// Every node of both trees, in iteration order: same key, depth and log-odds. Use it under
// ASSERT_NO_FATAL_FAILURE to stop at the first difference.
inline void expect_same_tree(const octomap::OcTree& a, const octomap::OcTree& b) {
  ASSERT_EQ(a.size(), b.size());
  auto it = a.begin_tree();
  auto other = b.begin_tree();
  for (; it != a.end_tree() && other != b.end_tree(); ++it, ++other) {
    ASSERT_EQ(it.getKey(), other.getKey());
    ASSERT_EQ(it.getDepth(), other.getDepth());
    ASSERT_EQ(it->getLogOdds(), other->getLogOdds());
  }
  EXPECT_TRUE(it == a.end_tree() && other == b.end_tree());
}

}  // namespace porthos::test
