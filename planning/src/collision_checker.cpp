#include "porthos/planning/collision_checker.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

namespace porthos::planning {

const WorldObject* PlanningScene::find_object(const std::string& name) const {
  for (const auto& object : objects) {
    if (object.name == name) return &object;
  }
  return nullptr;
}

namespace {

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

Geometry make_geometry(const Shape& shape, double padding) {
  const Eigen::Vector3d& s = shape.size;
  switch (shape.type) {
    case Shape::Type::box:
      return std::make_shared<fcl::Boxd>(2 * (s.x() + padding), 2 * (s.y() + padding),
                                         2 * (s.z() + padding));
    case Shape::Type::cylinder:
      return std::make_shared<fcl::Cylinderd>(s.x() + padding, 2 * (s.y() + padding));
    case Shape::Type::capsule:
      return std::make_shared<fcl::Capsuled>(s.x() + padding, 2 * s.y());
    case Shape::Type::sphere:
      return std::make_shared<fcl::Sphered>(s.x() + padding);
    case Shape::Type::plane:
      return std::make_shared<fcl::Halfspaced>(Eigen::Vector3d::UnitZ(), 0.0);
  }
  throw std::logic_error("unknown shape type");
}

// A robot part: one shape of a link, or of an object the robot holds.
struct Part {
  int link = -1;       // the link it moves with
  int attached = -1;   // index in scene.attached, -1 for the robot's own shapes
  std::string label;
  Isometry local = Isometry::Identity();  // link frame -> shape frame
  bool moving = true;
  std::unique_ptr<fcl::CollisionObjectd> object;
};

// Per-object labels for contacts against the world.
struct WorldEntry {
  std::string label;
  std::unique_ptr<fcl::CollisionObjectd> object;
};

struct FirstContact {
  fcl::CollisionRequestd request;
  bool found = false;
};

bool stop_at_first(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  auto* state = static_cast<FirstContact*>(data);
  if (state->found) return true;
  fcl::CollisionResultd result;
  fcl::collide(a, b, state->request, result);
  state->found = result.isCollision();
  return state->found;
}

// Manager callbacks get (tree object, query) in either order: the world object is the one whose
// user data holds a label (robot parts carry none).
const fcl::CollisionObjectd* world_side(const fcl::CollisionObjectd* a,
                                        const fcl::CollisionObjectd* b) {
  return a->getUserData() != nullptr ? a : b;
}

struct AllContacts {
  fcl::CollisionRequestd request;
  std::vector<std::pair<const fcl::CollisionObjectd*, fcl::Contactd>> found;
  std::size_t max = 16;
};

bool collect(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  auto* state = static_cast<AllContacts*>(data);
  fcl::CollisionResultd result;
  fcl::collide(a, b, state->request, result);
  if (result.isCollision()) {
    state->found.emplace_back(world_side(a, b), result.getContact(0));
  }
  return state->found.size() >= state->max;
}

struct Nearest {
  fcl::DistanceRequestd request;
  double distance = std::numeric_limits<double>::infinity();
  const fcl::CollisionObjectd* other = nullptr;
};

bool nearest(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data, double& best) {
  auto* state = static_cast<Nearest*>(data);
  fcl::DistanceResultd result;
  fcl::distance(a, b, state->request, result);
  if (result.min_distance < state->distance) {
    state->distance = result.min_distance;
    state->other = world_side(a, b);
  }
  best = state->distance;
  return state->distance <= 0.0;
}

}  // namespace

struct CollisionChecker::Impl {
  PlanningScenePtr scene;
  CollisionOptions options;
  std::vector<Part> parts;
  std::vector<std::pair<int, int>> self_pairs;  // indices into parts
  std::vector<WorldEntry> world;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  bool has_world = false;
  std::size_t checks = 0;

  Impl(PlanningScenePtr s, CollisionOptions o) : scene(std::move(s)), options(std::move(o)) {
    const auto& robot = *scene->robot;
    const auto moved = options.moving_variables.empty()
                           ? std::vector<bool>(robot.links().size(), true)
                           : robot.links_moved_by(options.moving_variables);
    for (std::size_t l = 0; l < robot.links().size(); ++l) {
      for (const auto& shape : robot.links()[l].shapes) {
        Part part;
        part.link = static_cast<int>(l);
        part.label = robot.links()[l].name;
        part.local = shape.origin;
        part.moving = moved[l];
        part.object = std::make_unique<fcl::CollisionObjectd>(make_geometry(shape, options.padding));
        part.object->setUserData(nullptr);
        parts.push_back(std::move(part));
      }
    }
    for (std::size_t a = 0; a < scene->attached.size(); ++a) {
      const auto& held = scene->attached[a];
      for (const auto& shape : held.shapes) {
        Part part;
        part.link = held.link;
        part.attached = static_cast<int>(a);
        part.label = "attached:" + held.name;
        part.local = held.link_to_object * shape.origin;
        part.moving = moved[held.link];
        part.object = std::make_unique<fcl::CollisionObjectd>(make_geometry(shape, 0.0));
        part.object->setUserData(nullptr);
        parts.push_back(std::move(part));
      }
    }
    if (options.self) build_self_pairs();

    if (options.objects) {
      for (const auto& object : scene->objects) {
        for (const auto& shape : object.shapes) {
          WorldEntry entry{"object:" + object.name,
                           std::make_unique<fcl::CollisionObjectd>(make_geometry(shape, 0.0))};
          entry.object->setTransform(object.pose * shape.origin);
          entry.object->computeAABB();
          world.push_back(std::move(entry));
        }
      }
    }
    if (options.octomap && scene->octree) {
      WorldEntry entry{"octomap", std::make_unique<fcl::CollisionObjectd>(
                                      std::make_shared<fcl::OcTreed>(scene->octree))};
      entry.object->computeAABB();
      world.push_back(std::move(entry));
    }
    std::vector<fcl::CollisionObjectd*> registered;
    for (auto& entry : world) {
      entry.object->setUserData(&entry.label);
      registered.push_back(entry.object.get());
    }
    if (!registered.empty()) {
      manager.registerObjects(registered);
      manager.setup();
      has_world = true;
    }
    // Parts that never move stand where the base puts them.
    pose(scene->current, /*moving_only=*/false);
  }

  void build_self_pairs() {
    const auto& acm = *scene->acm;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      for (std::size_t j = i + 1; j < parts.size(); ++j) {
        const Part& a = parts[i];
        const Part& b = parts[j];
        if (!a.moving && !b.moving) continue;
        if (a.attached >= 0 && b.attached >= 0) continue;
        if (a.attached < 0 && b.attached < 0) {
          if (a.link == b.link || acm.allowed(a.link, b.link)) continue;
        } else {
          const Part& held = a.attached >= 0 ? a : b;
          const Part& link = a.attached >= 0 ? b : a;
          const auto& touch = scene->attached[held.attached].touch_links;
          if (link.link == held.link ||
              std::find(touch.begin(), touch.end(), link.link) != touch.end()) {
            continue;
          }
        }
        self_pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
      }
    }
  }

  void pose(const JointVector& q, bool moving_only) {
    const auto links = forward_kinematics(*scene->robot, q);
    for (auto& part : parts) {
      if (moving_only && !part.moving) continue;
      part.object->setTransform(scene->base_pose * links[part.link] * part.local);
      part.object->computeAABB();
    }
  }

  bool collides_with_world(Part& part, FirstContact& state) {
    if (!has_world) return false;
    manager.collide(part.object.get(), &state, stop_at_first);
    return state.found;
  }
};

CollisionChecker::CollisionChecker(PlanningScenePtr scene, CollisionOptions options)
    : impl_(std::make_unique<Impl>(std::move(scene), std::move(options))) {}

CollisionChecker::~CollisionChecker() = default;

const PlanningScene& CollisionChecker::scene() const { return *impl_->scene; }
std::size_t CollisionChecker::checks() const { return impl_->checks; }

bool CollisionChecker::valid(const JointVector& q) {
  auto& s = *impl_;
  ++s.checks;
  s.pose(q, true);
  fcl::CollisionRequestd request;
  for (const auto& [i, j] : s.self_pairs) {
    auto* a = s.parts[i].object.get();
    auto* b = s.parts[j].object.get();
    if (!a->getAABB().overlap(b->getAABB())) continue;
    fcl::CollisionResultd result;
    if (fcl::collide(a, b, request, result) > 0) return false;
  }
  for (auto& part : s.parts) {
    if (!part.moving) continue;
    FirstContact state;
    if (s.collides_with_world(part, state)) return false;
  }
  return true;
}

std::vector<Contact> CollisionChecker::contacts(const JointVector& q, int max_contacts) {
  auto& s = *impl_;
  s.pose(q, true);
  std::vector<Contact> out;
  fcl::CollisionRequestd request(1, true);
  for (const auto& [i, j] : s.self_pairs) {
    if (static_cast<int>(out.size()) >= max_contacts) return out;
    auto* a = s.parts[i].object.get();
    auto* b = s.parts[j].object.get();
    if (!a->getAABB().overlap(b->getAABB())) continue;
    fcl::CollisionResultd result;
    if (fcl::collide(a, b, request, result) > 0) {
      const auto& c = result.getContact(0);
      out.push_back({s.parts[i].label, s.parts[j].label, c.pos, c.penetration_depth});
    }
  }
  if (!s.has_world) return out;
  for (auto& part : s.parts) {
    if (!part.moving) continue;
    if (static_cast<int>(out.size()) >= max_contacts) break;
    AllContacts state;
    state.request = request;
    state.max = static_cast<std::size_t>(max_contacts) - out.size();
    s.manager.collide(part.object.get(), &state, collect);
    for (const auto& [other, contact] : state.found) {
      const auto* label = static_cast<const std::string*>(other->getUserData());
      out.push_back({part.label, label != nullptr ? *label : "world", contact.pos,
                     contact.penetration_depth});
    }
  }
  return out;
}

Clearance CollisionChecker::clearance(const JointVector& q) {
  auto& s = *impl_;
  s.pose(q, true);
  Clearance best{std::numeric_limits<double>::infinity(), "", ""};
  fcl::DistanceRequestd request;
  for (const auto& [i, j] : s.self_pairs) {
    fcl::DistanceResultd result;
    fcl::distance(s.parts[i].object.get(), s.parts[j].object.get(), request, result);
    if (result.min_distance < best.distance) {
      best = {result.min_distance, s.parts[i].label, s.parts[j].label};
    }
  }
  if (s.has_world) {
    for (auto& part : s.parts) {
      if (!part.moving) continue;
      Nearest state;
      s.manager.distance(part.object.get(), &state, nearest);
      if (state.other != nullptr && state.distance < best.distance) {
        const auto* label = static_cast<const std::string*>(state.other->getUserData());
        best = {state.distance, part.label, label != nullptr ? *label : "world"};
      }
    }
  }
  if (!valid(q)) best.distance = std::min(best.distance, 0.0);
  return best;
}

}  // namespace porthos::planning
