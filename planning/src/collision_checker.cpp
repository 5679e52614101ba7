#include "porthos/planning/collision_checker.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <stdexcept>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <octomap/OcTree.h>

#include "fcl_geometry.hpp"
#include "obb.hpp"
#include "voxel_grid.hpp"

namespace porthos::planning {

const WorldObject* PlanningScene::find_object(const std::string& name) const {
  for (const auto& object : objects) {
    if (object.name == name) return &object;
  }
  return nullptr;
}

namespace {

// A robot part: one shape of a link, or of an object the robot holds.
struct Part {
  int link = -1;      // the link it moves with
  int attached = -1;  // index in scene.attached, -1 for the robot's own shapes
  std::string label;
  Isometry local = Isometry::Identity();  // link frame -> shape frame
  bool local_turns = false;               // local is not a pure shift (most shapes are)
  bool moving = true;
  std::unique_ptr<fcl::CollisionObjectd> object;       // padded: against the world
  std::unique_ptr<fcl::CollisionObjectd> self_object;  // unpadded: against the robot
  // Boxes holding the padded and the unpadded shape (none for a plane): where they are apart
  // from something, FCL need not be asked.
  std::optional<Eigen::Vector3d> padded_half;
  std::optional<Eigen::Vector3d> bare_half;
  Obb padded_box;
  Obb bare_box;
  const Obb* padded_bound() const { return padded_half ? &padded_box : nullptr; }
  fcl::AABBd padded_bounds;  // world bounds of the boxes
  fcl::AABBd bare_bounds;
  Isometry world = Isometry::Identity();  // the shape's pose
  bool synced = false;  // the FCL objects stand at `world` (valid() moves them only when asked)
};

// Per-object labels for contacts against the world.
struct WorldEntry {
  std::string label;
  std::unique_ptr<fcl::CollisionObjectd> object;
  std::optional<Obb> box;  // holds the object's shape (for free_travel); none: no proofs
};

// Per link, a bit per robot variable (of `moving`; empty: all) whose joint moves it.
std::vector<std::uint64_t> moving_masks(const RobotModel& robot, const std::vector<int>& moving) {
  std::vector<std::uint64_t> mask(robot.links().size(), 0);
  for (std::size_t l = 0; l < robot.links().size(); ++l) {
    const auto& link = robot.links()[l];
    mask[l] = link.parent >= 0 ? mask[link.parent] : 0;
    const bool checked =
        moving.empty() || std::find(moving.begin(), moving.end(), link.variable) != moving.end();
    if (link.variable >= 0 && checked) mask[l] |= std::uint64_t{1} << link.variable;
  }
  return mask;
}

// m: a lower bound on the distance between two axis-aligned boxes (the widest gap along an axis).
double separation(const fcl::AABBd& a, const fcl::AABBd& b) {
  return (a.min_ - b.max_).cwiseMax(b.min_ - a.max_).maxCoeff();
}

// fcl::AABBd::overlap, inline (FCL's is a call into the library on the hot path). As FCL's, a
// NaN bound overlaps everything: the safe answer.
bool overlap(const fcl::AABBd& a, const fcl::AABBd& b) {
  return !((a.min_.array() > b.max_.array()).any() || (a.max_.array() < b.min_.array()).any());
}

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

// m: world_clearance looks for the OctoMap's nearest cell this far around each part in the grid.
constexpr double kNearCells = 0.15;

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
  // Self pairs grouped by the links (or held objects) they belong to, so one test of the groups'
  // bounding boxes can skip all their shape pairs.
  struct GroupPair {
    int a = -1;
    int b = -1;
    std::vector<std::pair<int, int>> parts;  // indices into parts
  };
  std::vector<GroupPair> self_pairs;
  std::vector<int> part_group;  // a robot part's link, or links + attached index
  // Per part, a bit per robot variable that moves it (of those checked): for free_travel.
  std::vector<std::uint64_t> part_mask;
  bool masks_fit = true;  // the robot has at most 64 variables
  std::vector<fcl::AABBd> group_boxes;
  std::vector<bool> group_started;  // scratch for pose()
  JointVector posed_q;              // the moving links stand at this configuration (when `posed`)
  bool posed = false;
  bool posed_lazy = false;           // ... with the FCL objects of some parts left behind
  std::vector<Isometry> link_poses;  // world; only the moving links change per query
  Isometry base_pose;                // the root link in the world
  std::vector<bool> link_moving;
  std::vector<WorldEntry> world;  // known objects
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::unique_ptr<WorldEntry> octree_entry;
  std::shared_ptr<const VoxelGrid> voxels;  // null without an OctoMap
  std::unique_ptr<fcl::CollisionObjectd> voxel_cell;
  bool has_world = false;
  std::size_t checks = 0;

  Impl(PlanningScenePtr s, CollisionOptions o)
      : scene(std::move(s)), options(std::move(o)), base_pose(scene->base_pose) {
    const auto& robot = *scene->robot;
    const auto moved = options.moving_variables.empty()
                           ? std::vector<bool>(robot.links().size(), true)
                           : robot.links_moved_by(options.moving_variables);
    link_moving = moved;
    for (std::size_t l = 0; l < robot.links().size(); ++l) {
      for (const auto& shape : robot.links()[l].shapes) {
        Part part;
        part.link = static_cast<int>(l);
        part.label = robot.links()[l].name;
        part.local = shape.origin;
        part.moving = moved[l];
        add_part(std::move(part), shape);
      }
    }
    for (std::size_t a = 0; a < scene->attached.size(); ++a) {
      const auto& held = scene->attached[a];
      for (const auto& shape : held.shapes) {
        // What the robot holds keeps the same margin from the world as the robot itself.
        Part part;
        part.link = held.link;
        part.attached = static_cast<int>(a);
        part.label = "attached:" + held.name;
        part.local = held.link_to_object * shape.origin;
        part.moving = moved[held.link];
        add_part(std::move(part), shape);
      }
    }
    masks_fit = robot.variables().size() <= 64;
    const auto mask = masks_fit ? moving_masks(robot, options.moving_variables)
                                : std::vector<std::uint64_t>(robot.links().size(), 0);
    for (const auto& part : parts) part_mask.push_back(mask[part.link]);
    if (options.self) build_self_pairs();

    if (options.objects) add_objects();
    // An empty tree (no root: just after start-up or a reset) is left out: FCL dereferences its
    // missing root in distance queries.
    if (options.octomap && scene->octree && scene->octree->getRoot() != nullptr) {
      // The tree itself serves contacts and distances; the hot path uses its occupancy grid.
      octree_entry = std::make_unique<WorldEntry>(WorldEntry{
          "octomap",
          std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::OcTreed>(scene->octree)),
          std::nullopt});
      octree_entry->object->computeAABB();
      octree_entry->object->setUserData(&octree_entry->label);
      voxels = VoxelGrid::of(scene->octree);
      voxel_cell = voxels->make_cell();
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

  // `part`'s shapes for `shape`: padded against the world, bare against the robot (whose links
  // touch by design), with the boxes that hold them.
  void add_part(Part part, const Shape& shape) {
    part.local_turns = part.local.linear() != Eigen::Matrix3d::Identity();
    part.object = std::make_unique<fcl::CollisionObjectd>(make_geometry(shape, options.padding));
    part.object->setUserData(nullptr);
    part.self_object = std::make_unique<fcl::CollisionObjectd>(make_geometry(shape, 0.0));
    if (options.box_proofs) {
      part.padded_half = bounding_half_extents(shape, options.padding);
      part.bare_half = bounding_half_extents(shape, 0.0);
    }
    parts.push_back(std::move(part));
  }

  void add_objects() {
    for (const auto& object : scene->objects) {
      for (const auto& shape : object.shapes) {
        WorldEntry entry{"object:" + object.name,
                         std::make_unique<fcl::CollisionObjectd>(make_geometry(shape, 0.0)),
                         std::nullopt};
        Isometry pose = object.pose * shape.origin;
        if (shape.type == Shape::Type::plane)
          pose.translate(Eigen::Vector3d(0, 0, -kPlaneHalfDepth));
        entry.object->setTransform(pose);
        entry.object->computeAABB();
        const auto half = shape.type == Shape::Type::plane
                              ? Eigen::Vector3d(kPlaneHalfWidth, kPlaneHalfWidth, kPlaneHalfDepth)
                              : bounding_half_extents(shape, 0.0);
        if (half) entry.box = place(*half, pose);
        world.push_back(std::move(entry));
      }
    }
  }

  int group_of(const Part& part) const {
    return part.attached >= 0 ? static_cast<int>(scene->robot->links().size()) + part.attached
                              : part.link;
  }

  void build_self_pairs() {
    const auto& acm = *scene->acm;
    const std::size_t links = scene->robot->links().size();
    group_boxes.resize(links + scene->attached.size());
    group_started.resize(group_boxes.size());
    for (const auto& part : parts) part_group.push_back(group_of(part));
    std::map<std::pair<int, int>, std::size_t> index;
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
        auto key = std::minmax(part_group[i], part_group[j]);
        auto [it, added] = index.try_emplace({key.first, key.second}, self_pairs.size());
        if (added) self_pairs.push_back({key.first, key.second, {}});
        self_pairs[it->second].parts.emplace_back(static_cast<int>(i), static_cast<int>(j));
      }
    }
  }

  // True when some pair of robot parts (not allowed to touch) collides.
  bool self_collides() {
    fcl::CollisionRequestd request;
    for (const auto& group : self_pairs) {
      if (!overlap(group_boxes[group.a], group_boxes[group.b])) continue;
      for (const auto& [i, j] : group.parts) {
        if (!overlap(bare_aabb(parts[i]), bare_aabb(parts[j]))) continue;
        if (parts[i].bare_half && parts[j].bare_half &&
            apart(parts[i].bare_box, parts[j].bare_box)) {
          continue;
        }
        sync(parts[i]);
        sync(parts[j]);
        fcl::CollisionResultd result;
        if (fcl::collide(parts[i].self_object.get(), parts[j].self_object.get(), request, result) >
            0) {
          return true;
        }
      }
    }
    return false;
  }

  template <class F>
  void for_each_self_pair(F&& f) {
    for (const auto& group : self_pairs) {
      for (const auto& [i, j] : group.parts) f(i, j);
    }
  }

  // Places the links and parts for q. `lazy`: the FCL objects of parts with boxes move only when
  // sync() asks (valid() and free_travel() mostly need only the boxes).
  void pose(const JointVector& q, bool moving_only, bool lazy = false) {
    // Callers may ask more than one question of one configuration.
    if (moving_only && posed && (lazy || !posed_lazy) && q == posed_q) return;
    posed = moving_only;
    posed_lazy = lazy;
    if (moving_only) posed_q = q;
    const auto& links = scene->robot->links();
    if (link_poses.empty()) link_poses.resize(links.size());
    for (std::size_t l = 0; l < links.size(); ++l) {
      if (moving_only && !link_moving[l]) continue;
      const auto& link = links[l];
      const Isometry& parent = link.parent >= 0 ? link_poses[link.parent] : base_pose;
      place_link(link, parent, q, link_poses[l]);
    }
    for (std::size_t p = 0; p < parts.size(); ++p) {
      auto& part = parts[p];
      if (moving_only && !part.moving) continue;
      const Isometry& link_pose = link_poses[part.link];
      if (part.local_turns) {
        compose(link_pose, part.local, part.world);
      } else {
        part.world.translation().noalias() =
            link_pose.linear() * part.local.translation() + link_pose.translation();
        part.world.linear() = link_pose.linear();
      }
      if (part.padded_half) {
        part.padded_box = place(*part.padded_half, part.world);
        set_aabb(part.padded_box, part.padded_bounds);
      }
      if (part.bare_half) {
        part.bare_box = place(*part.bare_half, part.world);
        set_aabb(part.bare_box, part.bare_bounds);
      }
      part.synced = false;
      if (!lazy || !part.bare_half || !part.padded_half) sync(part);
    }
    if (group_boxes.empty()) return;
    std::fill(group_started.begin(), group_started.end(), false);
    for (std::size_t p = 0; p < parts.size(); ++p) {
      // A group is one link's parts (and what it holds): all moving or all standing, and the
      // standing ones keep the boxes of the last full pose.
      if (moving_only && !parts[p].moving) continue;
      const int g = part_group[p];
      const fcl::AABBd& box = bare_aabb(parts[p]);
      auto& group = group_boxes[g];
      if (!group_started[g]) {
        group = box;
        group_started[g] = true;
      } else {
        group.min_ = group.min_.cwiseMin(box.min_);
        group.max_ = group.max_.cwiseMax(box.max_);
      }
    }
  }

  // Moves the part's FCL objects to where pose() put it.
  static void sync(Part& part) {
    if (part.synced) return;
    part.object->setTransform(part.world);
    part.object->computeAABB();
    part.self_object->setTransform(part.world);
    part.self_object->computeAABB();
    part.synced = true;
  }

  // The box's axis-aligned bounds (in place: FCL's constructors are calls into the library).
  static void set_aabb(const Obb& box, fcl::AABBd& bounds) {
    const Eigen::Vector3d half = aabb_half(box);
    bounds.min_ = box.center - half;
    bounds.max_ = box.center + half;
  }

  // Axis-aligned bounds of the unpadded shape (of its box, which holds it).
  static const fcl::AABBd& bare_aabb(Part& part) {
    if (part.bare_half) return part.bare_bounds;
    sync(part);
    return part.self_object->getAABB();
  }

  bool collides_with_world(Part& part, FirstContact& state) {
    if (!has_world) return false;
    sync(part);
    manager.collide(part.object.get(), &state, stop_at_first);
    return state.found;
  }
};

CollisionChecker::CollisionChecker(PlanningScenePtr scene, CollisionOptions options)
    : impl_(std::make_unique<Impl>(std::move(scene), std::move(options))) {}

CollisionChecker::~CollisionChecker() = default;

void CollisionChecker::set_base_pose(const Isometry& base) {
  impl_->base_pose = base;
  impl_->pose(impl_->scene->current, /*moving_only=*/false);  // the links that never move, too
}

const PlanningScene& CollisionChecker::scene() const { return *impl_->scene; }
std::size_t CollisionChecker::checks() const { return impl_->checks; }

bool CollisionChecker::valid(const JointVector& q) {
  auto& s = *impl_;
  ++s.checks;
  s.pose(q, true, /*lazy=*/true);
  // The world first: where the planner's states collide, it is mostly with the world.
  for (auto& part : s.parts) {
    if (!part.moving) continue;
    if (s.has_world) {
      FirstContact state;
      if (s.collides_with_world(part, state)) return false;
    }
    if (!s.voxels) continue;
    const auto exact = [&part]() -> const fcl::CollisionObjectd& {
      Impl::sync(part);
      return *part.object;
    };
    const fcl::AABBd range =
        part.padded_half ? part.padded_bounds : (Impl::sync(part), part.object->getAABB());
    if (s.voxels->collides(range, part.padded_bound(), exact, *s.voxel_cell)) return false;
  }
  return !s.self_collides();
}

double CollisionChecker::free_travel(const JointVector& q, const std::vector<double>& rates,
                                     double cap) {
  auto& s = *impl_;
  ++s.checks;
  if (!s.masks_fit) return 0.0;
  s.pose(q, true, /*lazy=*/true);
  const auto rate_of = [&](std::uint64_t mask) {
    double rate = 0.0;
    for (; mask != 0; mask &= mask - 1) rate += rates[std::countr_zero(mask)];
    return rate;
  };
  double limit = cap;
  // Two parts that may not touch come closer by at most the motion of the joints between them
  // (those that move one and not the other).
  for (const auto& group : s.self_pairs) {
    for (const auto& [i, j] : group.parts) {
      const Part& a = s.parts[i];
      const Part& b = s.parts[j];
      if (!a.bare_half || !b.bare_half) return 0.0;
      const double rate = rate_of(s.part_mask[i] ^ s.part_mask[j]);
      const double apart_by = separation(a.bare_bounds, b.bare_bounds);
      if (rate > 0.0 && apart_by >= limit * rate) continue;  // far enough apart
      const double gap = box_gap(a.bare_box, b.bare_box);
      if (gap <= 0.0) return 0.0;
      if (rate > 0.0) limit = std::min(limit, gap / rate);  // rate 0: they keep their distance
    }
  }
  // The padded parts against the world: the padding holds while they move less than the gap.
  for (std::size_t p = 0; p < s.parts.size(); ++p) {
    const Part& part = s.parts[p];
    if (!part.moving) continue;
    if (!part.padded_half) return 0.0;
    // Without motion, a distance above 0 here is one all along.
    const double rate = std::max(rate_of(s.part_mask[p]), 1e-9);
    for (const auto& entry : s.world) {
      if (!entry.box) return 0.0;
      if (separation(part.padded_bounds, entry.object->getAABB()) >= limit * rate) continue;
      const double gap = box_gap(part.padded_box, *entry.box);
      if (gap <= 0.0) return 0.0;
      limit = std::min(limit, gap / rate);
    }
    if (s.voxels) {
      const double gap = s.voxels->gap(part.padded_box, limit * rate);
      if (gap <= 0.0) return 0.0;
      limit = std::min(limit, gap / rate);
    }
  }
  return limit;
}

std::vector<Contact> CollisionChecker::contacts(const JointVector& q, int max_contacts) {
  auto& s = *impl_;
  s.pose(q, true);
  std::vector<Contact> out;
  fcl::CollisionRequestd request(1, true);
  s.for_each_self_pair([&](int i, int j) {
    if (static_cast<int>(out.size()) >= max_contacts) return;
    auto* a = s.parts[i].self_object.get();
    auto* b = s.parts[j].self_object.get();
    if (!a->getAABB().overlap(b->getAABB())) return;
    fcl::CollisionResultd result;
    if (fcl::collide(a, b, request, result) > 0) {
      const auto& c = result.getContact(0);
      out.push_back({s.parts[i].label, s.parts[j].label, c.pos, c.penetration_depth});
    }
  });
  for (auto& part : s.parts) {
    if (!part.moving) continue;
    if (static_cast<int>(out.size()) >= max_contacts) break;
    AllContacts state;
    state.request = request;
    state.max = static_cast<std::size_t>(max_contacts) - out.size();
    if (s.has_world) s.manager.collide(part.object.get(), &state, collect);
    if (s.octree_entry && state.found.size() < state.max) {
      collect(part.object.get(), s.octree_entry->object.get(), &state);
    }
    for (const auto& [other, contact] : state.found) {
      const auto* label = static_cast<const std::string*>(other->getUserData());
      out.push_back({part.label, label != nullptr ? *label : "world", contact.pos,
                     contact.penetration_depth});
    }
  }
  return out;
}

std::vector<std::pair<int, int>> CollisionChecker::self_near(
    const JointVector& q, const std::function<bool(int, int)>& wanted) {
  auto& s = *impl_;
  s.pose(q, true);
  std::vector<std::pair<int, int>> out;
  fcl::CollisionRequestd request;
  s.for_each_self_pair([&](int i, int j) {
    if (wanted && !wanted(s.parts[i].link, s.parts[j].link)) return;
    auto* a = s.parts[i].object.get();  // padded
    auto* b = s.parts[j].object.get();
    if (!a->getAABB().overlap(b->getAABB())) return;
    fcl::CollisionResultd result;
    if (fcl::collide(a, b, request, result) > 0) out.emplace_back(s.parts[i].link, s.parts[j].link);
  });
  return out;
}

Clearance CollisionChecker::clearance(const JointVector& q) {
  auto& s = *impl_;
  s.pose(q, true);
  Clearance best{std::numeric_limits<double>::infinity(), "", ""};
  fcl::DistanceRequestd request;
  s.for_each_self_pair([&](int i, int j) {
    fcl::DistanceResultd result;
    fcl::distance(s.parts[i].self_object.get(), s.parts[j].self_object.get(), request, result);
    if (result.min_distance < best.distance) {
      best = {result.min_distance, s.parts[i].label, s.parts[j].label};
    }
  });
  const Clearance world = world_clearance(q);
  if (world.distance < best.distance) best = world;
  if (!valid(q)) best.distance = std::min(best.distance, 0.0);
  return best;
}

Clearance CollisionChecker::world_clearance(const JointVector& q) {
  auto& s = *impl_;
  s.pose(q, true);
  Clearance best{std::numeric_limits<double>::infinity(), "", ""};
  const auto keep = [&](const Part& part, const Nearest& state) {
    if (state.other != nullptr && state.distance < best.distance) {
      const auto* label = static_cast<const std::string*>(state.other->getUserData());
      best = {state.distance, part.label, label != nullptr ? *label : "world"};
    }
  };
  // The OctoMap's nearest cell is looked for in the grid, kNearCells around each part; a part
  // with none that near needs the tree itself only if nothing else is nearer than that.
  std::vector<Part*> far_from_cells;
  if (s.has_world || s.octree_entry) {
    for (auto& part : s.parts) {
      if (!part.moving) continue;
      Nearest state;
      if (s.has_world) s.manager.distance(part.object.get(), &state, nearest);
      if (s.octree_entry) {
        if (!part.padded_half) {  // no box to search the grid with: the tree
          double unused = 0.0;
          nearest(part.object.get(), s.octree_entry->object.get(), &state, unused);
          keep(part, state);
          continue;
        }
        const double near =
            s.voxels->distance(*part.object, part.padded_box, *s.voxel_cell, kNearCells);
        if (!std::isfinite(near)) {
          far_from_cells.push_back(&part);
        } else if (near < state.distance) {
          state.distance = near;
          state.other = s.octree_entry->object.get();
        }
      }
      keep(part, state);
    }
  }
  if (best.distance >= kNearCells) {
    for (Part* part : far_from_cells) {
      Nearest state;
      double unused = 0.0;
      nearest(part->object.get(), s.octree_entry->object.get(), &state, unused);
      keep(*part, state);
    }
  }
  return best;
}

}  // namespace porthos::planning
