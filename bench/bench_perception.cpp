// Perception figures in the render thread's shoes: render rates (RGB, depth; 640x480, 320x240),
// depth-to-cloud, Kinect model, self-filter and OctoMap integration per frame, against OctoMap's
// own insertPointCloud measured in the same run on the same frame.

#include <chrono>
#include <cstdio>
#include <functional>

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

// Mean milliseconds of `fn` over `n` runs (after one warm-up run).
double time_ms(int n, const std::function<void()>& fn) {
  fn();
  const auto start = Clock::now();
  for (int i = 0; i < n; ++i) fn();
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count() / n;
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

  render::RenderRequest kinect;
  kinect.view.camera_id = scene->robot.kinect_camera();
  kinect.rgb = false;
  auto frame = renderer.render(state, kinect);
  const render::KinectModel model;
  const auto raw = frame.depth;
  const double noise_ms = time_ms(20, [&] {
    frame.depth = raw;
    model.apply(frame.depth, 1);
  });
  const double cloud_ms = time_ms(
      20, [&] { perception::depth_to_cloud(frame, perception::CloudFrame::world, 1, false); });
  const auto shapes = perception::robot_shapes(*scene->model, renderer.pose(state), scene->robot);
  std::vector<std::uint8_t> mask;
  const double mask_ms = time_ms(20, [&] { mask = perception::self_mask(frame, shapes, 0.03); });
  std::printf("per 640x480 Kinect frame\n");
  std::printf("  Kinect model (range, noise, quantisation) %6.2f ms\n", noise_ms);
  std::printf("  depth to world cloud                      %6.2f ms\n", cloud_ms);
  std::printf("  self-filter (robot mask)                  %6.2f ms\n", mask_ms);

  // OctoMap: a fresh tree per run (the first frame is the most expensive).
  perception::IntegrationResult last;
  const double ours_ms = time_ms(5, [&] {
    octomap::OcTree tree(0.03);
    last = perception::integrate_frame(tree, frame, mask, {4.0});
  });
  octomap::Pointcloud cloud;
  const auto points = perception::depth_to_cloud(frame, perception::CloudFrame::world, 1, false);
  for (std::size_t i = 0, j = 0; i < frame.depth.size(); ++i) {
    if (!(frame.depth[i] > 0.0f)) continue;
    if (!mask[i]) cloud.push_back(points.points[j][0], points.points[j][1], points.points[j][2]);
    ++j;
  }
  const octomap::point3d origin(frame.camera.position[0], frame.camera.position[1],
                                frame.camera.position[2]);
  const double plain_ms = time_ms(2, [&] {
    octomap::OcTree tree(0.03);
    tree.insertPointCloud(cloud, origin, 4.0, false, false);
  });
  const double discrete_ms = time_ms(3, [&] {
    octomap::OcTree tree(0.03);
    tree.insertPointCloud(cloud, origin, 4.0, false, true);
    tree.updateInnerOccupancy();
  });
  const double discretize_ms = time_ms(3, [&] {
    octomap::OcTree tree(0.03);
    tree.insertPointCloud(cloud, origin, 4.0, true, true);
    tree.updateInnerOccupancy();
  });
  std::printf("OctoMap at 3 cm, one full frame (%zu points, %zu occupied + %zu free cells)\n",
              last.points, last.occupied_cells, last.free_cells);
  std::printf("  insertPointCloud, plain                   %7.1f ms  (baseline)\n", plain_ms);
  std::printf("  insertPointCloud, lazy                    %7.1f ms  ratio %.3f\n", discrete_ms,
              discrete_ms / plain_ms);
  std::printf("  insertPointCloud, discretize + lazy       %7.1f ms  ratio %.3f\n", discretize_ms,
              discretize_ms / plain_ms);
  std::printf("  porthos integrate_frame (with cloud build) %6.1f ms  ratio %.3f\n", ours_ms,
              ours_ms / plain_ms);
  std::printf("  full pipeline: render + model + mask + integrate = %.1f ms\n",
              renderer.render(state, kinect).render_ms + noise_ms + mask_ms + ours_ms);
  return 0;
}
