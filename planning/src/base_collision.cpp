#include "porthos/planning/base_collision.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <octomap/OcTree.h>

#include "fcl_geometry.hpp"
#include "porthos/planning/kinematics.hpp"
#include "voxel_grid.hpp"

namespace porthos::planning {

namespace {

struct Part {
  Isometry root_to_shape = Isometry::Identity();
  std::unique_ptr<fcl::CollisionObjectd> object;
};

struct Query {
  fcl::CollisionRequestd request;
  std::set<std::string>* labels = nullptr;  // null: stop at the first contact
  bool found = false;
};

bool on_pair(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  auto* query = static_cast<Query*>(data);
  fcl::CollisionResultd result;
  fcl::collide(a, b, query->request, result);
  if (!result.isCollision()) return false;
  query->found = true;
  if (query->labels == nullptr) return true;
  const auto* world = a->getUserData() != nullptr ? a : b;
  query->labels->insert(*static_cast<const std::string*>(world->getUserData()));
  return false;
}

// The OctoMap's occupied voxels between `low` and `high` (world z), each extended to a full
// column from `low` to `high`.
std::unique_ptr<octomap::OcTree> projected_columns(const octomap::OcTree& tree, double low,
                                                   double high) {
  const double r = tree.getResolution();
  auto columns = std::make_unique<octomap::OcTree>(r);
  std::set<std::pair<long, long>> cells;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const double z = it.getZ();
    if (z + size / 2 < low || z - size / 2 > high) continue;
    const int n = std::max(1, static_cast<int>(std::lround(size / r)));
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const double x = it.getX() - size / 2 + (i + 0.5) * r;
        const double y = it.getY() - size / 2 + (j + 0.5) * r;
        cells.emplace(std::lround(std::floor(x / r)), std::lround(std::floor(y / r)));
      }
    }
  }
  for (const auto& [i, j] : cells) {
    for (double z = low + r / 2; z < high + r / 2; z += r) {
      columns->updateNode(octomap::point3d((i + 0.5) * r, (j + 0.5) * r, z), true, true);
    }
  }
  columns->updateInnerOccupancy();
  return columns;
}

}  // namespace

Pose2D base_pose_2d(const PlanningScene& scene) {
  const auto& pose = scene.base_pose;
  const Eigen::Vector3d x_axis = pose.linear().col(0);
  return {pose.translation().x(), pose.translation().y(), std::atan2(x_axis.y(), x_axis.x())};
}

struct BaseCollisionChecker::Impl {
  PlanningScenePtr scene;
  BaseCollisionOptions options;
  double root_height = 0.0;
  std::vector<Part> parts;
  Part hull;              // the box around every part: one query clears most free poses
  double hull_top = 0.0;  // its top, in the root frame
  double radius = 0.0;
  std::vector<std::string> labels;  // user data of the world's objects
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> world;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::shared_ptr<const VoxelGrid> columns;
  std::unique_ptr<fcl::CollisionObjectd> cell;
  std::size_t checks = 0;
  std::optional<Bounds2D> extent;

  Impl(PlanningScenePtr s, BaseCollisionOptions o) : scene(std::move(s)), options(std::move(o)) {
    root_height = scene->base_pose.translation().z();
    const auto& robot = *scene->robot;
    const auto links = forward_kinematics(robot, scene->current);
    const auto left_out = options.without_variables.empty()
                              ? std::vector<bool>(robot.links().size(), false)
                              : robot.links_moved_by(options.without_variables);
    for (std::size_t l = 0; l < robot.links().size(); ++l) {
      if (left_out[l]) continue;
      for (const auto& shape : robot.links()[l].shapes) {
        add_part(links[l] * shape.origin, make_geometry(shape, options.padding));
      }
    }
    for (const auto& held : scene->attached) {
      if (left_out[held.link]) continue;
      for (const auto& shape : held.shapes) {
        add_part(links[held.link] * held.link_to_object * shape.origin, make_geometry(shape, 0.0));
      }
    }
    build_hull();

    for (const auto& object : scene->objects) {
      for (const auto& shape : object.shapes) {
        if (shape.type == Shape::Type::plane) continue;
        fcl::CollisionObjectd probe(make_geometry(shape, 0.0));
        probe.setTransform(object.pose * shape.origin);
        probe.computeAABB();
        const auto& box = probe.getAABB();
        if (!extent) extent = Bounds2D{box.min_.x(), box.max_.x(), box.min_.y(), box.max_.y()};
        extent->x_low = std::min(extent->x_low, box.min_.x());
        extent->x_high = std::max(extent->x_high, box.max_.x());
        extent->y_low = std::min(extent->y_low, box.min_.y());
        extent->y_high = std::max(extent->y_high, box.max_.y());
      }
    }
    labels.reserve(scene->objects.size());
    for (const auto& object : scene->objects) labels.push_back("object:" + object.name);
    std::vector<fcl::CollisionObjectd*> registered;
    if (options.objects) {
      for (std::size_t k = 0; k < scene->objects.size(); ++k) {
        const auto& object = scene->objects[k];
        for (const auto& shape : object.shapes) {
          if (shape.type == Shape::Type::plane) continue;  // the floor carries the robot
          auto entry = std::make_unique<fcl::CollisionObjectd>(make_geometry(shape, 0.0));
          entry->setTransform(object.pose * shape.origin);
          entry->computeAABB();
          entry->setUserData(&labels[k]);
          registered.push_back(entry.get());
          world.push_back(std::move(entry));
        }
      }
    }
    if (!registered.empty()) {
      manager.registerObjects(registered);
      manager.setup();
    }
    if (options.octomap && scene->octree && scene->octree->getRoot() != nullptr) {
      const double top = root_height + hull_top + options.padding;
      const auto tree = projected_columns(*scene->octree, options.floor_clearance, top);
      columns = std::make_shared<const VoxelGrid>(*tree);
      cell = columns->make_cell();
    }
  }

  void add_part(const Isometry& pose, const std::shared_ptr<fcl::CollisionGeometryd>& geometry) {
    Part part{pose, std::make_unique<fcl::CollisionObjectd>(geometry)};
    parts.push_back(std::move(part));
  }

  void build_hull() {
    fcl::AABBd box;
    bool first = true;
    for (auto& part : parts) {
      part.object->setTransform(part.root_to_shape);
      part.object->computeAABB();
      if (first)
        box = part.object->getAABB();
      else
        box += part.object->getAABB();
      first = false;
    }
    if (first) return;
    const Eigen::Vector3d centre = box.center();
    hull.root_to_shape = Isometry(Eigen::Translation3d(centre));
    hull.object = std::make_unique<fcl::CollisionObjectd>(
        std::make_shared<fcl::Boxd>(box.width(), box.height(), box.depth()));
    hull_top = box.max_.z();
    for (double x : {box.min_.x(), box.max_.x()}) {
      for (double y : {box.min_.y(), box.max_.y()}) radius = std::max(radius, std::hypot(x, y));
    }
  }

  Isometry world_pose(const Pose2D& pose) const {
    Isometry t = Isometry::Identity();
    t.translate(Eigen::Vector3d(pose.x, pose.y, root_height));
    t.rotate(Eigen::AngleAxisd(pose.theta, Eigen::Vector3d::UnitZ()));
    return t;
  }

  static void place(Part& part, const Isometry& root) {
    part.object->setTransform(root * part.root_to_shape);
    part.object->computeAABB();
  }

  bool hits_world(Part& part, std::set<std::string>* found) {
    if (world.empty()) return false;
    Query query;
    query.labels = found;
    manager.collide(part.object.get(), &query, on_pair);
    return query.found;
  }

  bool hits_columns(Part& part) { return columns && columns->collides(*part.object, *cell); }

  bool valid(const Pose2D& pose) {
    ++checks;
    if (!hull.object) return true;
    const Isometry root = world_pose(pose);
    place(hull, root);
    const bool near_world = hits_world(hull, nullptr);
    const bool near_columns = hits_columns(hull);
    if (!near_world && !near_columns) return true;
    for (auto& part : parts) {
      place(part, root);
      if (near_world && hits_world(part, nullptr)) return false;
      if (near_columns && hits_columns(part)) return false;
    }
    return true;
  }

  std::vector<std::string> contacts(const Pose2D& pose) {
    const Isometry root = world_pose(pose);
    std::set<std::string> found;
    bool octomap = false;
    for (auto& part : parts) {
      place(part, root);
      hits_world(part, &found);
      octomap = octomap || hits_columns(part);
    }
    std::vector<std::string> out(found.begin(), found.end());
    if (octomap) out.push_back("octomap");
    return out;
  }
};

BaseCollisionChecker::BaseCollisionChecker(PlanningScenePtr scene, BaseCollisionOptions options)
    : impl_(std::make_unique<Impl>(std::move(scene), std::move(options))) {}
BaseCollisionChecker::~BaseCollisionChecker() = default;

bool BaseCollisionChecker::valid(const Pose2D& pose) { return impl_->valid(pose); }
std::vector<std::string> BaseCollisionChecker::contacts(const Pose2D& pose) {
  return impl_->contacts(pose);
}
double BaseCollisionChecker::footprint_radius() const { return impl_->radius; }
std::size_t BaseCollisionChecker::checks() const { return impl_->checks; }
std::optional<Bounds2D> BaseCollisionChecker::world_extent() const { return impl_->extent; }

}  // namespace porthos::planning
