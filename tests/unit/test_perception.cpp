// Rendering and perception on the real model: metric depth against known geometry, the Kinect
// model, point clouds, self-filtering and OctoMap integration.

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "octree_compare.hpp"
#include "perception/octomap_integrator.hpp"
#include "perception/point_cloud.hpp"
#include "perception/self_filter.hpp"
#include "render/kinect_model.hpp"
#include "render/renderer.hpp"
#include "test_support.hpp"

using namespace porthos;

namespace {

model::ScenePtr depth_box_scene() { return test::scene(PORTHOS_TEST_SCENES "/depth_box.xml"); }

double& qpos_of(const model::Scene& scene, sim::StateSnapshot& state, const char* joint) {
  return state.qpos[scene.model->jnt_qposadr[mj_name2id(scene.model.get(), mjOBJ_JOINT, joint)]];
}

// A snapshot of `scene` at its home keyframe with the target box's face at x = face_x and the
// arm lowered out of the Kinect's view.
sim::StateSnapshot box_state(const model::ScenePtr& scene, double face_x) {
  sim::Simulation simulation(scene);
  auto state = test::snapshot(simulation);
  qpos_of(*scene, state, "target_x") = face_x;
  qpos_of(*scene, state, "shoulder_base") = -1.2;
  qpos_of(*scene, state, "shoulder_pitch") = 0.9;
  qpos_of(*scene, state, "elbow_pitch") = 0.9;
  return state;
}

render::RenderRequest camera(const model::Scene& scene, const char* name, int w = 640,
                             int h = 480) {
  render::RenderRequest request;
  request.view.camera_id = mj_name2id(scene.model.get(), mjOBJ_CAMERA, name);
  request.width = w;
  request.height = h;
  return request;
}

}  // namespace

class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = depth_box_scene();
    renderer_ = std::make_unique<render::Renderer>(scene_);
  }
  static void TearDownTestSuite() { renderer_.reset(); }
  static model::ScenePtr scene_;
  static std::unique_ptr<render::Renderer> renderer_;
};
model::ScenePtr RendererTest::scene_;
std::unique_ptr<render::Renderer> RendererTest::renderer_;

TEST_F(RendererTest, DepthOfAFacingWallIsItsDistanceAtEveryPixel) {
  for (double face : {0.8, 1.5, 2.5, 3.5, 4.5}) {
    const auto frame = renderer_->render(box_state(scene_, face), camera(*scene_, "level_cam"));
    // Every pixel whose ray meets the face above the floor reads the face's distance (the face
    // is perpendicular to the optical axis), and its point lies on the face's plane.
    int checked = 0;
    for (int v = 0; v < frame.height; ++v) {
      const double slope = (v + 0.5 - frame.intrinsics.cy) / frame.intrinsics.fy;  // down
      if (1.2 - slope * (face - 0.3) < 0.02) continue;  // this row meets the floor first
      for (int u = 0; u < frame.width; ++u) {
        const float z = frame.depth[static_cast<std::size_t>(v) * frame.width + u];
        ASSERT_NEAR(z, face - 0.3, 0.01) << u << "," << v << " face at " << face;
        const auto p = perception::camera_to_world(
            frame.camera, perception::back_project(frame.intrinsics, u, v, z));
        ASSERT_NEAR(p[0], face, 0.01);
        ++checked;
      }
    }
    EXPECT_GT(checked, 100000) << face;
  }
}

TEST_F(RendererTest, KinectDepthAndCloudAgreeWithAnInclinedView) {
  // The Kinect looks 45 degrees down: its rays meet the face x = d at different depths.
  for (double face : {0.9, 1.3}) {
    const auto frame = renderer_->render(box_state(scene_, face), camera(*scene_, "kinect"));
    const auto& k = frame.intrinsics;
    int checked = 0;
    for (int v = 0; v < frame.height; v += 5) {
      for (int u = 0; u < frame.width; u += 5) {
        // Where this pixel's ray meets the plane x = face.
        const auto ray =
            perception::camera_to_world(frame.camera, perception::back_project(k, u, v, 1.0));
        const double dx = ray[0] - frame.camera.position[0];
        if (dx <= 1e-6) continue;
        const double depth = (face - frame.camera.position[0]) / dx;
        const double hit_z = frame.camera.position[2] + depth * (ray[2] - frame.camera.position[2]);
        if (hit_z < 0.05) continue;  // the floor comes first
        const float measured = frame.depth[static_cast<std::size_t>(v) * frame.width + u];
        if (measured < 0.6) continue;  // the lowered arm, near the camera
        ASSERT_NEAR(measured, depth, 0.01) << u << "," << v << " face " << face;
        const auto p =
            perception::camera_to_world(frame.camera, perception::back_project(k, u, v, measured));
        ASSERT_NEAR(p[0], face, 0.01);
        ++checked;
      }
    }
    EXPECT_GT(checked, 500) << face;
  }
}

TEST_F(RendererTest, KinectPoseAndOpticsMatchTheModel) {
  const auto frame = renderer_->render(box_state(scene_, 2.0), camera(*scene_, "kinect"));
  EXPECT_NEAR(frame.camera.position[0], 0.0681, 1e-3);
  EXPECT_NEAR(frame.camera.position[1], -0.0100, 1e-3);
  // vertical field of view 44 degrees at 480 rows
  EXPECT_NEAR(frame.intrinsics.fy, 240.0 / std::tan(22.0 * M_PI / 180.0), 0.5);
  // optical axis (third column) points ahead and 45 degrees down
  EXPECT_NEAR(frame.camera.rotation[2], 0.705, 0.01);
  EXPECT_NEAR(frame.camera.rotation[8], -0.709, 0.01);
}

TEST_F(RendererTest, RecoversFromALostContext) {
  const auto state = box_state(scene_, 2.0);
  const auto before = renderer_->render(state, camera(*scene_, "level_cam", 64, 48));
  renderer_->lose_context();
  const auto after = renderer_->render(state, camera(*scene_, "level_cam", 64, 48));
  EXPECT_EQ(renderer_->context_rebuilds(), 1);
  EXPECT_EQ(before.depth, after.depth);
}

TEST_F(RendererTest, RejectsSizesBeyondTheOffscreenBuffer) {
  const auto state = box_state(scene_, 2.0);
  EXPECT_THROW(renderer_->render(state, camera(*scene_, "kinect", renderer_->max_width() + 1, 10)),
               std::invalid_argument);
  EXPECT_THROW(renderer_->render(state, camera(*scene_, "kinect", 0, 10)), std::invalid_argument);
}

// A depth-only render draws in segmentation mode (no lighting or textures: ~1.6x faster on
// llvmpipe); its depth must be the full render's, pixel for pixel. In cylinder a translucent goal
// marker is in view: segmentation would draw it opaque (405 pixels differed), so there the
// renderer keeps the full mode.
TEST(Renderer, DepthAloneIsTheDepthOfAFullRender) {
  for (const char* name : {"table_can", "cylinder"}) {
    const auto scene = test::scene(name);
    sim::Simulation simulation(scene);
    render::Renderer renderer(scene);
    const auto state = test::snapshot(simulation);
    render::RenderRequest request;
    request.view.camera_id = scene->robot.kinect_camera();
    request.rgb = true;
    request.depth = true;
    const auto full = renderer.render(state, request);
    request.rgb = false;
    const auto depth_only = renderer.render(state, request);
    EXPECT_TRUE(depth_only.rgb.empty());
    ASSERT_EQ(full.depth.size(), depth_only.depth.size());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < full.depth.size(); ++i)
      differing += full.depth[i] != depth_only.depth[i];
    EXPECT_EQ(differing, 0u) << name;
    // And the full render after a depth-only one is lit again (not flat segment colours).
    request.rgb = true;
    EXPECT_EQ(renderer.render(state, request).rgb, full.rgb) << name;
  }
}

TEST(KinectModel, RangeLimitsQuantisationAndNoiseGrowingWithDistance) {
  render::KinectModel model;
  std::vector<float> near(20000, 0.3f), far(20000, 4.5f), one(20000, 1.0f), three(20000, 3.0f);
  model.apply(near, 0);
  model.apply(far, 0);
  EXPECT_TRUE(std::all_of(near.begin(), near.end(), [](float z) { return z == 0.0f; }));
  EXPECT_TRUE(std::all_of(far.begin(), far.end(), [](float z) { return z == 0.0f; }));
  model.apply(one, 1);
  model.apply(three, 1);
  const auto stddev = [](const std::vector<float>& v, double truth) {
    double sum = 0.0;
    for (float z : v) sum += (z - truth) * (z - truth);
    return std::sqrt(sum / v.size());
  };
  // sigma = 1.425e-3 z^2 plus the quantisation step (2.9e-3 z^2) / sqrt(12)
  const double s1 = stddev(one, 1.0);
  const double s3 = stddev(three, 3.0);
  EXPECT_NEAR(s1, 1.425e-3 * std::hypot(1.0, 0.58), 0.5e-3);
  EXPECT_NEAR(s3 / s1, 9.0, 1.5);
}

TEST(KinectModel, NoiseIsStandardNormal) {
  std::uint64_t state = 12345;
  double sum = 0.0, squares = 0.0, fourth = 0.0;
  int within_one = 0, beyond_two = 0;
  constexpr int kSamples = 400000;
  for (int i = 0; i < kSamples; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;  // any bits will do
    const double x = render::standard_normal(state ^ (state >> 29));
    sum += x;
    squares += x * x;
    fourth += x * x * x * x;
    within_one += std::abs(x) < 1.0;
    beyond_two += std::abs(x) > 2.0;
  }
  EXPECT_NEAR(sum / kSamples, 0.0, 0.01);
  EXPECT_NEAR(squares / kSamples, 1.0, 0.01);
  EXPECT_NEAR(fourth / kSamples, 3.0, 0.1);  // a normal's kurtosis; a uniform's is 1.8
  EXPECT_NEAR(within_one / double(kSamples), 0.6827, 0.005);
  EXPECT_NEAR(beyond_two / double(kSamples), 0.0455, 0.003);
  EXPECT_NEAR(render::standard_normal(0), -3.67, 0.01);
  EXPECT_NEAR(render::standard_normal(~0ULL), 3.67, 0.01);
}

TEST(KinectModel, SeededNoiseIsReproducible) {
  render::KinectModel model;
  std::vector<float> a(1000, 2.0f), b(1000, 2.0f), c(1000, 2.0f);
  model.apply(a, 7);
  model.apply(b, 7);
  model.apply(c, 8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  model.noise = false;
  std::vector<float> d(10, 2.0f);
  model.apply(d, 0);
  EXPECT_NEAR(d[0], 2.0, 2.0 * 2.0 * 2.9e-3);  // quantised only
}

TEST(PointCloud, PcdHeaderAndBinaryLayout) {
  perception::PointCloud cloud;
  cloud.points = {{1.0f, 2.0f, 3.0f}, {-1.0f, 0.5f, 0.25f}};
  const auto pcd = perception::encode_pcd_binary(cloud);
  const auto header_end = pcd.find("DATA binary\n") + 12;
  EXPECT_NE(pcd.find("FIELDS x y z\n"), std::string::npos);
  EXPECT_NE(pcd.find("POINTS 2\n"), std::string::npos);
  ASSERT_EQ(pcd.size(), header_end + 24);
  float y = 0.0f;
  std::memcpy(&y, pcd.data() + header_end + 16, 4);
  EXPECT_EQ(y, 0.5f);
}

// --- OctoMap integration in table_can ------------------------------------------------------

namespace {

struct TableCan {
  model::ScenePtr scene = test::scene("table_can");
  sim::Simulation simulation{scene};
  render::Renderer renderer{scene};

  void move_arm(std::map<std::string, double> positions, double seconds) {
    sim::ArmTargetsCommand request;
    request.positions = std::move(positions);
    simulation.apply(request);
    test::run(simulation, seconds);
  }

  // Renders a Kinect frame (noise on) and returns it with the robot's posed shapes.
  std::pair<render::Frame, std::vector<perception::RobotShape>> sense(std::uint64_t index) {
    const auto state = test::snapshot(simulation);
    render::RenderRequest request;
    request.view.camera_id = scene->robot.kinect_camera();
    request.rgb = false;
    auto frame = renderer.render(state, request);
    render::KinectModel{}.apply(frame.depth, index);
    auto shapes = perception::robot_shapes(*scene->model, renderer.pose(state), scene->robot);
    return {std::move(frame), std::move(shapes)};
  }
};

bool occupied(const octomap::OcTree& tree, double x, double y, double z) {
  const auto* node = tree.search(x, y, z);
  return node != nullptr && tree.isNodeOccupied(node);
}

bool known_free(const octomap::OcTree& tree, double x, double y, double z) {
  const auto* node = tree.search(x, y, z);
  return node != nullptr && !tree.isNodeOccupied(node);
}

// Occupied voxels whose centre lies inside the robot's (unpadded) geometry.
int voxels_on_robot(const octomap::OcTree& tree, const std::vector<perception::RobotShape>& robot) {
  int count = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const std::array<double, 3> c{it.getX(), it.getY(), it.getZ()};
    for (const auto& shape : robot) {
      if (perception::inside_padded(shape, c, 0.0)) {
        ++count;
        break;
      }
    }
  }
  return count;
}

}  // namespace

TEST(Octomap, TableTopAndCanAreOccupiedAtTheRightCells) {
  TableCan world;
  // Move the arm out of the Kinect's view of the can.
  world.move_arm({{"shoulder_base", -1.2}, {"shoulder_pitch", 0.9}, {"elbow_pitch", 0.9}}, 3.0);
  octomap::OcTree tree(0.03);
  for (std::uint64_t i = 0; i < 3; ++i) {
    const auto [frame, robot] = world.sense(i);
    const auto result =
        perception::integrate_frame(tree, frame, perception::self_mask(frame, robot, 0.03), {4.0});
    EXPECT_GT(result.occupied_cells, 1000u);
  }
  // The table top (0.38 m) in view, ahead and to both sides of the can.
  for (const auto& [x, y] :
       std::vector<std::pair<double, double>>{{0.62, 0.0}, {0.7, 0.25}, {0.7, -0.25}, {0.9, 0.1}}) {
    EXPECT_TRUE(occupied(tree, x, y, 0.375)) << x << "," << y;
  }
  // The can: its face toward the camera (x = 0.45) at several heights.
  for (double z : {0.41, 0.44, 0.47}) EXPECT_TRUE(occupied(tree, 0.455, 0.0, z)) << z;
  // Space above the table and in front of the can was seen free.
  EXPECT_TRUE(known_free(tree, 0.7, 0.0, 0.55));
  EXPECT_TRUE(known_free(tree, 0.6, 0.2, 0.50));
  // Nothing where there is nothing: above the can.
  EXPECT_FALSE(occupied(tree, 0.48, 0.0, 0.56));
}

// The map is OctoMap's own (insertPointCloud, discretised, lazy) of the same cloud, node for
// node: the dense key sets, inline ray walk and shared-path node updates change the speed only.
TEST(Octomap, IntegrationMakesTheMapOctomapMakes) {
  TableCan world;
  world.move_arm({{"shoulder_base", -1.2}, {"shoulder_pitch", 0.9}, {"elbow_pitch", 0.9}}, 2.0);
  octomap::OcTree ours(0.03);
  octomap::OcTree theirs(0.03);
  perception::FrameIntegrator integrator;
  for (std::uint64_t i = 0; i < 4; ++i) {
    if (i == 2) world.move_arm({{"shoulder_base", 0.3}, {"shoulder_pitch", 0.6}}, 0.5);
    const auto [frame, robot] = world.sense(i);
    const auto mask = perception::self_mask(frame, robot, 0.03);
    const double max_range = i == 3 ? 1.2 : 4.0;  // 1.2 m: most rays end beyond range
    const auto result = integrator.integrate(ours, frame, mask, {max_range});
    const auto cloud = perception::depth_to_cloud(frame, perception::CloudFrame::world, 1, false);
    octomap::Pointcloud kept;
    for (std::size_t p = 0, j = 0; p < frame.depth.size(); ++p) {
      if (!(frame.depth[p] > 0.0f)) continue;
      if (!mask[p]) kept.push_back(cloud.points[j][0], cloud.points[j][1], cloud.points[j][2]);
      ++j;
    }
    EXPECT_EQ(result.points, kept.size());
    const octomap::point3d origin(frame.camera.position[0], frame.camera.position[1],
                                  frame.camera.position[2]);
    theirs.insertPointCloud(kept, origin, max_range, true, true);
    theirs.updateInnerOccupancy();
    if (i == 1) {  // pruned blocks: updates must expand them as updateNode does
      ours.prune();
      theirs.prune();
    }
    ASSERT_NO_FATAL_FAILURE(test::expect_same_tree(ours, theirs)) << "frame " << i;
  }
}

TEST(Octomap, SelfFilterKeepsTheMovingArmOutOfTheMap) {
  for (const double padding : {0.03, -1.0}) {  // -1: filter off, to show the check can fail
    TableCan world;
    octomap::OcTree tree(0.03);
    int worst = 0;
    const std::vector<std::map<std::string, double>> poses = {
        {{"shoulder_base", 0.0}, {"shoulder_pitch", 0.7}, {"elbow_pitch", 0.8}},
        {{"shoulder_base", 0.4}, {"shoulder_pitch", 0.9}, {"elbow_pitch", 0.6}},
        {{"shoulder_base", -0.5}, {"shoulder_pitch", 1.0}, {"elbow_pitch", 0.3}}};
    std::uint64_t index = 0;
    for (const auto& pose : poses) {
      sim::ArmTargetsCommand request;
      request.positions = pose;
      world.simulation.apply(request);
      for (int k = 0; k < 4; ++k) {  // integrate while the arm is moving there
        test::run(world.simulation, 0.25);
        const auto [frame, robot] = world.sense(index++);
        const auto mask = padding >= 0 ? perception::self_mask(frame, robot, padding)
                                       : std::vector<std::uint8_t>{};
        perception::integrate_frame(tree, frame, mask, {4.0});
        worst = std::max(worst, voxels_on_robot(tree, robot));
      }
    }
    if (padding >= 0) {
      EXPECT_EQ(worst, 0);
    } else {
      EXPECT_GT(worst, 10);
    }
  }
}
