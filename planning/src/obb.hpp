#pragma once
// Oriented boxes around the planning model's shapes, and a separating-axis test between two of
// them: a cheap proof that two shapes are apart, so that FCL's exact test runs only where they
// may touch. A proof needs a gap of a micrometre, far above the test's rounding, so every answer
// the checker gives is still FCL's.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Core>

#include "porthos/planning/robot_model.hpp"

namespace porthos::planning {

struct Obb {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    // world
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: the box's axes in the world
  Eigen::Vector3d half = Eigen::Vector3d::Zero();      // m, half extents along them
};

// Half extents, in the shape's frame, of a box holding `shape` grown by `padding` as
// make_geometry grows it; none for a plane (a slab that needs no help).
inline std::optional<Eigen::Vector3d> bounding_half_extents(const Shape& shape, double padding) {
  const Eigen::Vector3d& s = shape.size;
  switch (shape.type) {
    case Shape::Type::box:
      return s + Eigen::Vector3d::Constant(padding);
    case Shape::Type::cylinder:
      return Eigen::Vector3d(s.x() + padding, s.x() + padding, s.y() + padding);
    case Shape::Type::capsule:  // FCL's capsule: radius + padding, the segment unchanged
      return Eigen::Vector3d(s.x() + padding, s.x() + padding, s.y() + s.x() + padding);
    case Shape::Type::sphere:
      return Eigen::Vector3d::Constant(s.x() + padding);
    case Shape::Type::plane:
      return std::nullopt;
  }
  return std::nullopt;
}

inline Obb place(const Eigen::Vector3d& half, const Isometry& pose) {
  return {pose.translation(), pose.linear(), half};
}

constexpr double kApartGap = 1e-6;  // m: what a proof of separation must leave between the boxes

// True when the point keeps more than `radius` + kApartGap from the box: a cheaper proof for a
// small cube (a sphere around it) far from a large box.
inline bool point_apart(const Obb& box, const Eigen::Vector3d& point, double radius) {
  const Eigen::Vector3d local = box.axes.transpose() * (point - box.center);
  const Eigen::Vector3d outside = (local.cwiseAbs() - box.half).cwiseMax(0.0);
  const double limit = radius + kApartGap;
  return outside.squaredNorm() > limit * limit;
}

// Gottschalk's 15 separating axes between a and b: calls visit(separation, length, cross) per
// axis, where separation is the boxes' gap along it scaled by its length (1 for a face axis, at
// most 1 for a cross axis a_i x b_j), until visit returns true. Returns whether one did.
template <class Visit>
bool visit_separating_axes(const Obb& a, const Obb& b, Visit visit) {
  const Eigen::Matrix3d r = a.axes.transpose() * b.axes;  // b's axes in a's frame
  const Eigen::Vector3d t = a.axes.transpose() * (b.center - a.center);
  // Near-parallel edges make the cross axes degenerate; the epsilon keeps them conservative.
  const Eigen::Matrix3d abs_r = r.cwiseAbs().array() + 1e-9;
  const Eigen::Vector3d& ha = a.half;
  const Eigen::Vector3d& hb = b.half;
  for (int i = 0; i < 3; ++i) {
    if (visit(std::abs(t[i]) - ha[i] - abs_r.row(i).dot(hb), 1.0, false)) return true;
  }
  for (int j = 0; j < 3; ++j) {
    if (visit(std::abs(t.dot(r.col(j))) - abs_r.col(j).dot(ha) - hb[j], 1.0, false)) return true;
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3;
    const int i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3;
      const int j2 = (j + 2) % 3;
      const double length = std::sqrt(std::max(0.0, 1.0 - r(i, j) * r(i, j)));
      const double distance = std::abs(t[i2] * r(i1, j) - t[i1] * r(i2, j));
      const double radius = ha[i1] * abs_r(i2, j) + ha[i2] * abs_r(i1, j) + hb[j1] * abs_r(i, j2) +
                            hb[j2] * abs_r(i, j1);
      if (visit(distance - radius, length, true)) return true;
    }
  }
  return false;
}

// True when some axis separates a and b by more than kApartGap.
inline bool apart(const Obb& a, const Obb& b) {
  return visit_separating_axes(a, b, [](double separation, double length, bool cross) {
    return separation > kApartGap * length + (cross ? 1e-9 : 0.0);
  });
}

// m: a lower bound on the distance between a and b (the widest separation over the 15 axes;
// not the distance itself, e.g. between two nearest corners), less kApartGap; <= 0 when they
// may touch.
inline double box_gap(const Obb& a, const Obb& b) {
  double gap = -std::numeric_limits<double>::infinity();
  visit_separating_axes(a, b, [&gap](double separation, double length, bool cross) {
    // Near-parallel edges: a face axis bounds the gap already.
    if (!cross || length >= 1e-3) gap = std::max(gap, separation / length);
    return false;
  });
  return gap - kApartGap;
}

// The axis-aligned bounds of a box: its centre +- these half extents.
inline Eigen::Vector3d aabb_half(const Obb& box) { return box.axes.cwiseAbs() * box.half; }

}  // namespace porthos::planning
