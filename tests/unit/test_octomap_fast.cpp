// The integrator's inline OctoMap arithmetic against OctoMap itself: the same ray voxels as
// computeRayKeys, and the same tree as updateNode, on random input.

#include <gtest/gtest.h>

#include <random>

#include "octree_compare.hpp"
#include "perception/octomap_integrator.hpp"
#include "perception/octree_update.hpp"
#include "perception/point_cloud.hpp"
#include "perception/voxel_ray.hpp"
#include "test_support.hpp"

using namespace porthos;

TEST(OctomapFast, WalkRayVisitsComputeRayKeysVoxels) {
  octomap::OcTree tree(0.03);
  const auto grid = perception::KeyGrid::of(tree);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coordinate(-3.0f, 3.0f);
  octomap::KeyRay expected;
  std::size_t voxels = 0;
  for (int i = 0; i < 20000; ++i) {
    const octomap::point3d origin(coordinate(rng), coordinate(rng), coordinate(rng));
    octomap::point3d end(coordinate(rng), coordinate(rng), coordinate(rng));
    if (i % 4 == 1) end.y() = origin.y();  // rays in an axis plane: a zero step
    if (i % 4 == 2)
      end = origin + octomap::point3d(0.01f, -0.02f, 0.005f);  // within a voxel or two
    ASSERT_TRUE(tree.computeRayKeys(origin, end, expected));
    std::vector<octomap::OcTreeKey> walked;
    ASSERT_TRUE(perception::walk_ray(
        grid, origin, end, [&](const octomap::OcTreeKey& key) { walked.push_back(key); }));
    if (i % 4 == 3) {  // from a voxel centre at 45 degrees: exact ties between axes
      const octomap::point3d centre = tree.keyToCoord(tree.coordToKey(origin));
      const float d = 0.03f * static_cast<float>(1 + i % 40);
      ASSERT_TRUE(
          tree.computeRayKeys(centre, centre + octomap::point3d(d, -d, i % 8 ? 0 : d), expected));
      walked.clear();
      perception::walk_ray(grid, centre, centre + octomap::point3d(d, -d, i % 8 ? 0 : d),
                           [&](const octomap::OcTreeKey& key) { walked.push_back(key); });
    }
    ASSERT_EQ(walked.size(), expected.size()) << i;
    ASSERT_TRUE(std::equal(walked.begin(), walked.end(), expected.begin())) << i;
    voxels += walked.size();
  }
  EXPECT_GT(voxels, 1000000u);  // the rays were long enough to mean something
  octomap::OcTreeKey key;
  EXPECT_FALSE(grid.key(octomap::point3d(2000.0f, 0.0f, 0.0f), key));  // outside the tree
  EXPECT_FALSE(perception::walk_ray(grid, {0, 0, 0}, {2000.0f, 0, 0}, [](const auto&) {}));
}

TEST(OctomapFast, UpdateNodesMakesUpdateNodesTree) {
  octomap::OcTree ours(0.05);
  octomap::OcTree theirs(0.05);
  // A block hit until every voxel saturates and pruned to one leaf; hit again (updateNode's early
  // exit at a pruned leaf), then cleared (the leaf expanded back).
  std::vector<octomap::OcTreeKey> block;
  for (int x = 0; x < 8; ++x) {
    for (int y = 0; y < 8; ++y) {
      for (int z = 0; z < 8; ++z) {
        block.emplace_back(static_cast<octomap::key_type>(32768 + 16 + x),
                           static_cast<octomap::key_type>(32768 + 16 + y),
                           static_cast<octomap::key_type>(32768 + 16 + z));
      }
    }
  }
  for (int round = 0; round < 12; ++round) {
    const bool occupied = round < 10;
    perception::update_nodes(ours, block, occupied);
    for (const auto& key : block) theirs.updateNode(key, occupied, true);
    if (round == 7) {
      ours.updateInnerOccupancy();
      theirs.updateInnerOccupancy();
      ours.prune();
      theirs.prune();
    }
    ASSERT_NO_FATAL_FAILURE(test::expect_same_tree(ours, theirs)) << "block round " << round;
  }
  std::mt19937 rng(3);
  // A small region, so keys repeat across rounds: nodes saturate, and pruning then leaves whole
  // blocks as single leaves, both paths of updateNode's early exit.
  std::uniform_int_distribution<int> offset(-12, 12);
  for (int round = 0; round < 40; ++round) {
    std::vector<octomap::OcTreeKey> keys;
    keys.reserve(600);
    for (int i = 0; i < 600; ++i) {
      keys.emplace_back(static_cast<octomap::key_type>(32768 + offset(rng)),
                        static_cast<octomap::key_type>(32768 + offset(rng)),
                        static_cast<octomap::key_type>(32768 + offset(rng) / 4));
    }
    std::sort(keys.begin(), keys.end(), [](const auto& a, const auto& b) {
      return std::tie(a[2], a[1], a[0]) < std::tie(b[2], b[1], b[0]);
    });
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    const bool occupied = round % 3 != 0;
    perception::update_nodes(ours, keys, occupied);
    for (const auto& key : keys) theirs.updateNode(key, occupied, true);
    if (round % 5 == 4) {
      ours.updateInnerOccupancy();
      theirs.updateInnerOccupancy();
      ours.prune();
      theirs.prune();
    }
    ASSERT_NO_FATAL_FAILURE(test::expect_same_tree(ours, theirs)) << "round " << round;
  }
  ours.updateInnerOccupancy();
  theirs.updateInnerOccupancy();
  test::expect_same_tree(ours, theirs);
}

// End points far beyond max_range (the floor's horizon with the Kinect model off) clear only up to
// max_range and must not size the integrator's voxel box by their own span: the map is still
// OctoMap's, and the frame takes no more than ordinary memory.
TEST(OctomapFast, FarEndPointsOnlyClearUpToMaxRange) {
  render::Frame frame;
  frame.width = 160;
  frame.height = 120;
  frame.intrinsics = {140.0, 140.0, 80.0, 60.0};
  frame.camera.position = {0.1, 0.0, 1.0};
  frame.camera.rotation = {0, 0, 1, -1, 0, 0, 0, -1, 0};  // looking along +x
  frame.depth.resize(static_cast<std::size_t>(frame.width) * frame.height);
  for (int v = 0; v < frame.height; ++v) {
    for (int u = 0; u < frame.width; ++u) {  // a near wall on the left, 40-400 m on the right
      frame.depth[static_cast<std::size_t>(v) * frame.width + u] =
          u < 60 ? 2.0f + 0.01f * v : 40.0f * static_cast<float>(1 + (u * 7 + v * 3) % 10);
    }
  }
  octomap::OcTree ours(0.05);
  octomap::OcTree theirs(0.05);
  perception::FrameIntegrator integrator;
  const auto result = integrator.integrate(ours, frame, {}, {3.0});
  const auto cloud = perception::depth_to_cloud(frame, perception::CloudFrame::world, 1, false);
  octomap::Pointcloud points;
  for (const auto& p : cloud.points) points.push_back(p[0], p[1], p[2]);
  theirs.insertPointCloud(points, octomap::point3d(0.1f, 0.0f, 1.0f), 3.0, true, true);
  theirs.updateInnerOccupancy();
  EXPECT_EQ(result.points, points.size());
  EXPECT_GT(result.occupied_cells, 100u);  // the near wall
  EXPECT_GT(result.free_cells, 1000u);
  test::expect_same_tree(ours, theirs);
}
