// Perception figures in the render thread's shoes: render rates (RGB, depth; 640x480, 320x240),
// depth-to-cloud, Kinect model, self-filter and OctoMap integration per frame, against OctoMap's
// own insertPointCloud measured in the same run on the same frame.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include <octomap/OcTree.h>

#include "perception/octomap_integrator.hpp"
#include "perception/point_cloud.hpp"
#include "perception/self_filter.hpp"
#include "render/kinect_model.hpp"
#include "render/renderer.hpp"
#include "sim/simulation.hpp"

using namespace porthos;
using Clock = std::chrono::steady_clock;

namespace {

// Mean milliseconds of `fn` over `n` runs (after one warm-up run; `n` 0: one run, no warm-up).
double time_ms(int n, const std::function<void()>& fn) {
  if (n == 0) {
    const auto start = Clock::now();
    fn();
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  }
  fn();
  const auto start = Clock::now();
  for (int i = 0; i < n; ++i) fn();
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count() / n;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// Occupied and free leaves at the finest level.
std::pair<std::size_t, std::size_t> count_leaves(const octomap::OcTree& tree) {
  std::size_t occupied = 0;
  std::size_t free = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const auto weight = std::size_t{1} << (3 * (tree.getTreeDepth() - it.getDepth()));
    (tree.isNodeOccupied(*it) ? occupied : free) += weight;
  }
  return {occupied, free};
}

void bench_render(const model::ScenePtr& scene, render::Renderer& renderer,
                  const sim::StateSnapshot& state) {
  std::printf("render (table_can, Kinect camera, OSMesa, fast settings)\n");
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{320, 240}}) {
    for (const bool depth : {false, true}) {
      render::RenderRequest request;
      request.view.camera_id = scene->robot.kinect_camera();
      request.width = w;
      request.height = h;
      request.rgb = !depth;
      request.depth = depth;
      const double ms = time_ms(100, [&] { renderer.render(state, request); });
      std::printf("  %dx%d %-5s %6.2f ms/frame  %6.0f frames/s\n", w, h, depth ? "depth" : "rgb",
                  ms, 1000.0 / ms);
    }
  }
}

// The first version of the Kinect model: the standard library's generator and normal
// distribution, one pixel after another. The baseline for KinectModel::apply.
void reference_kinect_model(const render::KinectModel& model, std::vector<float>& depth) {
  std::mt19937_64 rng(model.seed * 0x9E3779B97F4A7C15ULL + 1);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  const double sigma = model.noise_coefficient * model.focal_baseline;
  for (float& z : depth) {
    if (!(z >= model.min_range && z <= model.max_range)) {
      z = 0.0f;
      continue;
    }
    double disparity = model.focal_baseline / z + sigma * gaussian(rng);
    disparity = std::round(disparity / model.disparity_step) * model.disparity_step;
    const double measured = model.focal_baseline / disparity;
    z = (measured >= model.min_range && measured <= model.max_range) ? static_cast<float>(measured)
                                                                     : 0.0f;
  }
}

// Applies the model to `frame` and returns its milliseconds.
double bench_kinect_model(render::Frame& frame) {
  const render::KinectModel model;
  const auto raw = frame.depth;
  std::vector<float> depth;
  const double ms = time_ms(20, [&] {
    depth = raw;
    model.apply(depth, 1);
  });
  const double reference_ms = time_ms(20, [&] {
    depth = raw;
    reference_kinect_model(model, depth);
  });
  model.apply(frame.depth, 1);
  std::printf("per 640x480 Kinect frame\n");
  std::printf(
      "  Kinect model (range, noise, quantisation) %6.2f ms  (std::normal_distribution "
      "%.2f ms, ratio %.3f)\n",
      ms, reference_ms, ms / reference_ms);
  return ms;
}

// OctoMap, each method on the same cloud: into a fresh tree (the first frame, the most
// expensive), and into a tree that already holds the frame (the live map's usual case). Returns
// the integrator's milliseconds on the second.
double bench_octomap(const render::Frame& frame, const std::vector<std::uint8_t>& mask) {
  octomap::Pointcloud cloud;
  const auto points = perception::depth_to_cloud(frame, perception::CloudFrame::world, 1, false);
  for (std::size_t i = 0, j = 0; i < frame.depth.size(); ++i) {
    if (!(frame.depth[i] > 0.0f)) continue;
    if (!mask[i]) cloud.push_back(points.points[j][0], points.points[j][1], points.points[j][2]);
    ++j;
  }
  const octomap::point3d origin(frame.camera.position[0], frame.camera.position[1],
                                frame.camera.position[2]);
  perception::FrameIntegrator integrator;
  perception::IntegrationResult last;
  using Method = std::function<void(octomap::OcTree&)>;
  const std::vector<std::pair<const char*, Method>> methods = {
      {"insertPointCloud, plain",
       [&](octomap::OcTree& tree) { tree.insertPointCloud(cloud, origin, 4.0, false, false); }},
      {"insertPointCloud, lazy",
       [&](octomap::OcTree& tree) {
         tree.insertPointCloud(cloud, origin, 4.0, false, true);
         tree.updateInnerOccupancy();
       }},
      {"insertPointCloud, discretize + lazy",
       [&](octomap::OcTree& tree) {
         tree.insertPointCloud(cloud, origin, 4.0, true, true);
         tree.updateInnerOccupancy();
       }},
      {"porthos FrameIntegrator (with cloud build)",
       [&](octomap::OcTree& tree) { last = integrator.integrate(tree, frame, mask, {4.0}); }}};
  // Interleaved rounds, so a slow spell of the machine hits every method alike. A tree's
  // destructor is outside the timing.
  constexpr int kRounds = 5;
  std::vector<std::vector<double>> fresh(methods.size());
  std::vector<std::vector<double>> again(methods.size());
  std::vector<std::pair<std::size_t, std::size_t>> leaves(methods.size());
  for (int round = 0; round < kRounds; ++round) {
    for (std::size_t m = 0; m < methods.size(); ++m) {
      if (m == 0 && round >= 2) continue;  // the plain insert takes ~200 ms: two rounds
      octomap::OcTree tree(0.03);
      fresh[m].push_back(time_ms(0, [&] { methods[m].second(tree); }));
      again[m].push_back(time_ms(0, [&] { methods[m].second(tree); }));
      leaves[m] = count_leaves(tree);
    }
  }
  std::printf("OctoMap at 3 cm, one full frame (%zu points, %zu occupied + %zu free cells)\n",
              last.points, last.occupied_cells, last.free_cells);
  std::printf("  %-44s %9s %9s  %s\n", "median ms", "fresh", "again",
              "after both: occupied/free voxels");
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::printf("  %-44s %9.2f %9.2f  %zu/%zu", methods[m].first, median(fresh[m]),
                median(again[m]), leaves[m].first, leaves[m].second);
    if (m + 1 == methods.size()) {  // against OctoMap's best mode
      std::printf("  ratio to discretize + lazy: %.3f fresh, %.3f again",
                  median(fresh[m]) / median(fresh[2]), median(again[m]) / median(again[2]));
    }
    std::printf("\n");
  }
  return median(again.back());
}

}  // namespace

int main() {
  model::install_mujoco_handlers();
  const auto scene = model::load_scene("table_can", PORTHOS_MJCF_DIR);
  sim::Simulation simulation(scene);
  // The thesis's set-up: the arm out of the Kinect's view of the can.
  simulation.teleport(std::nullopt,
                      {{"shoulder_base", -1.2}, {"shoulder_pitch", 0.9}, {"elbow_pitch", 0.9}});
  for (int i = 0; i < 500; ++i) simulation.step();
  sim::StateSnapshot state;
  simulation.fill_snapshot(state);
  render::Renderer renderer(scene);
  bench_render(scene, renderer, state);

  render::RenderRequest kinect;
  kinect.view.camera_id = scene->robot.kinect_camera();
  kinect.rgb = false;
  auto frame = renderer.render(state, kinect);
  const double noise_ms = bench_kinect_model(frame);
  const double cloud_ms = time_ms(
      20, [&] { perception::depth_to_cloud(frame, perception::CloudFrame::world, 1, false); });
  const auto shapes = perception::robot_shapes(*scene->model, renderer.pose(state), scene->robot);
  std::vector<std::uint8_t> mask;
  const double mask_ms = time_ms(20, [&] { mask = perception::self_mask(frame, shapes, 0.03); });
  std::printf("  depth to world cloud                      %6.2f ms\n", cloud_ms);
  std::printf("  self-filter (robot mask)                  %6.2f ms\n", mask_ms);
  const double integrate_ms = bench_octomap(frame, mask);
  std::printf("  full pipeline: render + model + mask + integrate = %.1f ms\n",
              renderer.render(state, kinect).render_ms + noise_ms + mask_ms + integrate_ms);
  return 0;
}
