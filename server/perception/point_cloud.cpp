#include "perception/point_cloud.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

namespace porthos::perception {

PointCloud depth_to_cloud(const render::Frame& frame, CloudFrame cloud_frame, int stride,
                          bool with_rgb) {
  PointCloud cloud;
  if (cloud_frame == CloudFrame::world) cloud.sensor = frame.camera;
  const bool colour = with_rgb && !frame.rgb.empty();
  for (int v = 0; v < frame.height; v += stride) {
    for (int u = 0; u < frame.width; u += stride) {
      const std::size_t index = static_cast<std::size_t>(v) * frame.width + u;
      const float z = frame.depth[index];
      if (!(z > 0.0f)) continue;
      auto p = back_project(frame.intrinsics, u, v, z);
      if (cloud_frame == CloudFrame::world) p = camera_to_world(frame.camera, p);
      cloud.points.push_back(
          {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])});
      if (colour) {
        const std::uint8_t* c = frame.rgb.data() + index * 3;
        cloud.rgb.push_back((std::uint32_t{c[0]} << 16) | (std::uint32_t{c[1]} << 8) | c[2]);
      }
    }
  }
  return cloud;
}

namespace {

// Rotation matrix (row-major) to a quaternion (w, x, y, z).
std::array<double, 4> quaternion(const std::array<double, 9>& r) {
  std::array<double, 4> q{};
  const double trace = r[0] + r[4] + r[8];
  if (trace > 0.0) {
    const double s = std::sqrt(trace + 1.0) * 2.0;
    q = {0.25 * s, (r[7] - r[5]) / s, (r[2] - r[6]) / s, (r[3] - r[1]) / s};
  } else if (r[0] > r[4] && r[0] > r[8]) {
    const double s = std::sqrt(1.0 + r[0] - r[4] - r[8]) * 2.0;
    q = {(r[7] - r[5]) / s, 0.25 * s, (r[1] + r[3]) / s, (r[2] + r[6]) / s};
  } else if (r[4] > r[8]) {
    const double s = std::sqrt(1.0 + r[4] - r[0] - r[8]) * 2.0;
    q = {(r[2] - r[6]) / s, (r[1] + r[3]) / s, 0.25 * s, (r[5] + r[7]) / s};
  } else {
    const double s = std::sqrt(1.0 + r[8] - r[0] - r[4]) * 2.0;
    q = {(r[3] - r[1]) / s, (r[2] + r[6]) / s, (r[5] + r[7]) / s, 0.25 * s};
  }
  return q;
}

}  // namespace

std::string encode_pcd_binary(const PointCloud& cloud) {
  const bool colour = !cloud.rgb.empty();
  const auto q = quaternion(cloud.sensor.rotation);
  std::ostringstream header;
  header << "# .PCD v0.7 - Point Cloud Data file format\n"
         << "VERSION 0.7\n"
         << (colour ? "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
                    : "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n")
         << "WIDTH " << cloud.points.size() << "\nHEIGHT 1\n"
         << "VIEWPOINT " << cloud.sensor.position[0] << ' ' << cloud.sensor.position[1] << ' '
         << cloud.sensor.position[2] << ' ' << q[0] << ' ' << q[1] << ' ' << q[2] << ' ' << q[3]
         << "\nPOINTS " << cloud.points.size() << "\nDATA binary\n";
  std::string out = header.str();
  const std::size_t point_bytes = colour ? 16 : 12;
  const std::size_t offset = out.size();
  out.resize(offset + cloud.points.size() * point_bytes);
  char* data = out.data() + offset;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    std::memcpy(data + i * point_bytes, cloud.points[i].data(), 12);
    // PCL packs rgb as the bits of a float.
    if (colour) std::memcpy(data + i * point_bytes + 12, &cloud.rgb[i], 4);
  }
  return out;
}

}  // namespace porthos::perception
