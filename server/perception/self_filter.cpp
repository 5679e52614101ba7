#include "perception/self_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "perception/point_cloud.hpp"

namespace porthos::perception {

namespace {

// Half extents of the shape's local bounding box.
std::array<double, 3> half_extents(const RobotShape& s) {
  switch (s.type) {
    case mjGEOM_BOX:
    case mjGEOM_ELLIPSOID:
      return s.size;
    case mjGEOM_SPHERE:
      return {s.size[0], s.size[0], s.size[0]};
    case mjGEOM_CYLINDER:
      return {s.size[0], s.size[0], s.size[1]};
    case mjGEOM_CAPSULE:
      return {s.size[0], s.size[0], s.size[1] + s.size[0]};
    default:
      return s.size;
  }
}

std::array<double, 3> to_local(const RobotShape& s, const std::array<double, 3>& p) {
  const double d[3] = {p[0] - s.position[0], p[1] - s.position[1], p[2] - s.position[2]};
  const auto& r = s.rotation;
  return {r[0] * d[0] + r[3] * d[1] + r[6] * d[2], r[1] * d[0] + r[4] * d[1] + r[7] * d[2],
          r[2] * d[0] + r[5] * d[1] + r[8] * d[2]};
}

}  // namespace

std::vector<RobotShape> robot_shapes(const mjModel& model, const mjData& data,
                                     const model::RobotLayout& robot) {
  std::vector<RobotShape> shapes;
  for (int body : robot.bodies()) {
    for (int g = model.body_geomadr[body]; g < model.body_geomadr[body] + model.body_geomnum[body];
         ++g) {
      if (model.geom_contype[g] == 0 && model.geom_conaffinity[g] == 0) continue;  // decoration
      RobotShape shape;
      shape.type = model.geom_type[g];
      for (int k = 0; k < 3; ++k) {
        shape.position[k] = data.geom_xpos[3 * g + k];
        shape.size[k] = model.geom_size[3 * g + k];
      }
      for (int k = 0; k < 9; ++k) shape.rotation[k] = data.geom_xmat[9 * g + k];
      shapes.push_back(shape);
    }
  }
  return shapes;
}

bool inside_padded(const RobotShape& shape, const std::array<double, 3>& p, double padding) {
  const auto q = to_local(shape, p);
  const auto& s = shape.size;
  switch (shape.type) {
    case mjGEOM_SPHERE:
      return std::hypot(q[0], q[1], q[2]) <= s[0] + padding;
    case mjGEOM_CYLINDER:
      return std::hypot(q[0], q[1]) <= s[0] + padding && std::abs(q[2]) <= s[1] + padding;
    case mjGEOM_CAPSULE: {
      const double z = std::clamp(q[2], -s[1], s[1]);
      return std::hypot(q[0], q[1], q[2] - z) <= s[0] + padding;
    }
    default: {  // box, and the bounding box of anything else
      const auto h = half_extents(shape);
      return std::abs(q[0]) <= h[0] + padding && std::abs(q[1]) <= h[1] + padding &&
             std::abs(q[2]) <= h[2] + padding;
    }
  }
}

std::vector<std::uint8_t> self_mask(const render::Frame& frame,
                                    const std::vector<RobotShape>& shapes, double padding) {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(frame.width) * frame.height, 0);
  // No depth point is nearer than the frame's closest reading: clip the shapes there.
  float nearest = std::numeric_limits<float>::infinity();
  for (float z : frame.depth) {
    if (z > 0.0f) nearest = std::min(nearest, z);
  }
  if (!std::isfinite(nearest)) return mask;
  const double clip = std::max(static_cast<double>(nearest) - padding, 1e-3);

  const auto& cam = frame.camera;
  const auto& k = frame.intrinsics;
  for (const auto& shape : shapes) {
    // The padded bounding box's corners in the optical frame.
    const auto h = half_extents(shape);
    std::array<std::array<double, 3>, 8> corners;
    for (int c = 0; c < 8; ++c) {
      const double local[3] = {(c & 1 ? 1 : -1) * (h[0] + padding),
                               (c & 2 ? 1 : -1) * (h[1] + padding),
                               (c & 4 ? 1 : -1) * (h[2] + padding)};
      double d[3];
      for (int i = 0; i < 3; ++i) {
        d[i] = shape.position[i] + shape.rotation[3 * i] * local[0] +
               shape.rotation[3 * i + 1] * local[1] + shape.rotation[3 * i + 2] * local[2] -
               cam.position[i];
      }
      const auto& r = cam.rotation;  // columns are the optical axes
      corners[c] = {r[0] * d[0] + r[3] * d[1] + r[6] * d[2],
                    r[1] * d[0] + r[4] * d[1] + r[7] * d[2],
                    r[2] * d[0] + r[5] * d[1] + r[8] * d[2]};
    }
    // Project the part of the box beyond the clip plane: corners in front of it, and where the
    // box's edges cross it.
    double u_min = std::numeric_limits<double>::infinity();
    double v_min = u_min;
    double u_max = -u_min;
    double v_max = -u_min;
    bool any = false;
    const auto project = [&](const std::array<double, 3>& p) {
      any = true;
      u_min = std::min(u_min, k.fx * p[0] / p[2] + k.cx);
      u_max = std::max(u_max, k.fx * p[0] / p[2] + k.cx);
      v_min = std::min(v_min, k.fy * p[1] / p[2] + k.cy);
      v_max = std::max(v_max, k.fy * p[1] / p[2] + k.cy);
    };
    for (const auto& c : corners) {
      if (c[2] >= clip) project(c);
    }
    for (int a = 0; a < 8; ++a) {
      for (int bit = 1; bit < 8; bit <<= 1) {
        const int b = a | bit;
        if (b == a) continue;
        const auto& p = corners[a];
        const auto& q = corners[b];
        if ((p[2] - clip) * (q[2] - clip) >= 0.0) continue;
        const double t = (clip - p[2]) / (q[2] - p[2]);
        project({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), clip});
      }
    }
    if (!any) continue;
    const int u0 = std::max(0, static_cast<int>(std::floor(u_min)) - 1);
    const int u1 = std::min(frame.width - 1, static_cast<int>(std::ceil(u_max)) + 1);
    const int v0 = std::max(0, static_cast<int>(std::floor(v_min)) - 1);
    const int v1 = std::min(frame.height - 1, static_cast<int>(std::ceil(v_max)) + 1);
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        const std::size_t index = static_cast<std::size_t>(v) * frame.width + u;
        const float z = frame.depth[index];
        if (mask[index] || !(z > 0.0f)) continue;
        const auto p = camera_to_world(cam, back_project(k, u, v, z));
        if (inside_padded(shape, p, padding)) mask[index] = 1;
      }
    }
  }
  return mask;
}

}  // namespace porthos::perception
