#pragma once
// Depth images to point clouds, and clouds to PCL's binary PCD format (read by PCL, Open3D and
// CloudCompare).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "render/frame.hpp"

namespace porthos::perception {

enum class CloudFrame {
  world,   // world coordinates
  camera,  // the camera's optical frame: x right, y down, z forward (ROS convention)
};

struct PointCloud {
  std::vector<std::array<float, 3>> points;
  std::vector<std::uint32_t> rgb;  // 0x00RRGGBB per point, empty when not requested
  render::CameraPose sensor;       // the sensor's optical frame in the cloud's frame
};

// One point per valid depth pixel (depth > 0), every `stride`-th pixel in both directions.
PointCloud depth_to_cloud(const render::Frame& frame, CloudFrame cloud_frame, int stride,
                          bool with_rgb);

// The point of pixel (u, v) at depth z, in the camera's optical frame. Pixel centres sit at +0.5.
// Inline, like camera_to_world: they run once per pixel.
inline std::array<double, 3> back_project(const render::Intrinsics& k, double u, double v,
                                          double z) {
  return {(u + 0.5 - k.cx) / k.fx * z, (v + 0.5 - k.cy) / k.fy * z, z};
}
// Camera optical frame to world.
inline std::array<double, 3> camera_to_world(const render::CameraPose& camera,
                                             const std::array<double, 3>& p) {
  const auto& r = camera.rotation;
  return {camera.position[0] + r[0] * p[0] + r[1] * p[1] + r[2] * p[2],
          camera.position[1] + r[3] * p[0] + r[4] * p[1] + r[5] * p[2],
          camera.position[2] + r[6] * p[0] + r[7] * p[1] + r[8] * p[2]};
}

std::string encode_pcd_binary(const PointCloud& cloud);

}  // namespace porthos::perception
