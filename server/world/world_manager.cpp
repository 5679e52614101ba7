#include "world/world_manager.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <limits>

#include <Eigen/Geometry>

#include "porthos/planning/collision_checker.hpp"
#include "porthos/planning/kinematics.hpp"
#include "porthos/planning/shape_distance.hpp"
#include "world/planning_scene_builder.hpp"

namespace porthos::world {

namespace {

using Isometry = Eigen::Isometry3d;

Isometry isometry(const std::array<double, 3>& p, const std::array<double, 4>& wxyz) {
  Isometry t = Isometry::Identity();
  t.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  t.linear() =
      Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized().toRotationMatrix();
  return t;
}

void split(const Isometry& t, std::array<double, 3>& p, std::array<double, 4>& wxyz) {
  const Eigen::Quaterniond q(t.linear());
  p = {t.translation().x(), t.translation().y(), t.translation().z()};
  wxyz = {q.w(), q.x(), q.y(), q.z()};
}

// The world pose of a body of the snapshot (world bodies only).
std::optional<Isometry> body_pose(const sim::StateSnapshot& state, int body) {
  for (const auto& b : state.world_bodies) {
    if (b.body == body) return isometry(b.position, b.quaternion);
  }
  return std::nullopt;
}

// The world pose of a robot link in the snapshot.
Isometry link_pose(const sim::StateSnapshot& state, int link) {
  const auto& scene = *state.scene;
  return world::base_pose(scene, state) *
         planning::link_pose(*scene.planning_robot, world::joint_vector(scene, state), link);
}

std::string free_joint_of(const mjModel& m, int body) {
  for (int j = m.body_jntadr[body]; j >= 0 && j < m.body_jntadr[body] + m.body_jntnum[body]; ++j) {
    if (m.jnt_type[j] == mjJNT_FREE) {
      const char* name = mj_id2name(&m, mjOBJ_JOINT, j);
      return name != nullptr ? name : "";
    }
  }
  return "";
}

planning::WorldObject planning_object(const SceneObject& object) {
  planning::WorldObject out;
  out.name = object.name;
  out.pose = isometry(object.position, object.quaternion);
  for (const auto& s : object.shapes) {
    planning::Shape shape;
    shape.origin = isometry(s.position, s.quaternion);
    switch (s.type) {
      case ObjectShape::Type::box:
        shape.type = planning::Shape::Type::box;
        shape.size = {s.size[0], s.size[1], s.size[2]};
        break;
      case ObjectShape::Type::cylinder:
        shape.type = planning::Shape::Type::cylinder;
        shape.size = {s.size[0], s.size[1], 0};
        break;
      case ObjectShape::Type::sphere:
        shape.type = planning::Shape::Type::sphere;
        shape.size = {s.size[0], 0, 0};
        break;
    }
    out.shapes.push_back(shape);
  }
  return out;
}

// Refuses an object that would appear inside the robot: MuJoCo would shove the arm (or the
// object) out of it at once, which is a corrupted simulation, not a scene.
void refuse_overlap_with_robot(const sim::StateSnapshot& state, const SceneObject& object) {
  auto scene = std::make_shared<planning::PlanningScene>(
      *world::build_planning_scene(state, nullptr, world::attached_objects(*state.scene)));
  scene->objects = {planning_object(object)};
  planning::CollisionOptions options;
  options.octomap = false;
  options.self = false;
  planning::CollisionChecker checker(scene, options);
  const auto contacts = checker.contacts(scene->current, 1);
  if (contacts.empty()) return;
  const auto& c = contacts.front();
  const std::string robot_part = c.first.starts_with("object:") ? c.second : c.first;
  throw Error(ErrorCode::overlaps_robot, "'" + object.name + "' would overlap the robot (" +
                                             robot_part +
                                             ") where it stands now; place it clear of the robot");
}

// The gripper holds only what is between its fingers or touches one of them, never at a distance:
// the object's surface within half the jaw's opening of the tool centre point.
void refuse_out_of_grasp(const sim::StateSnapshot& state, const std::string& object) {
  for (const auto& finger : state.fingers) {
    if (finger.touching == object) return;
  }
  const auto objects = world_objects(*state.scene, state);
  const auto it = std::find_if(objects.begin(), objects.end(),
                               [&](const planning::WorldObject& o) { return o.name == object; });
  if (it == objects.end()) return;
  const Eigen::Vector3d tcp(state.tcp_position[0], state.tcp_position[1], state.tcp_position[2]);
  double distance = std::numeric_limits<double>::infinity();
  for (const auto& shape : it->shapes) {
    distance = std::min(distance, planning::point_to_shape_distance(shape, it->pose, tcp));
  }
  const double reach = state.scene->robot.max_gripper_opening() / 2.0;
  if (distance > reach) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3f m", distance);
    throw Error(ErrorCode::not_between_fingers,
                "'" + object + "' is " + text +
                    " from the gripper's tool centre point; the gripper " +
                    "holds an object only between its fingers (within " +
                    std::to_string(std::lround(reach * 1000.0)) +
                    " mm) or touching one: move the gripper to it first");
  }
}

// " (objects: can, table)": what a request could have named.
std::string known_objects(const sim::StateSnapshot& state) {
  std::string names;
  for (const auto& object : world_objects(*state.scene, state)) {
    names += (names.empty() ? "" : ", ") + object.name;
  }
  return " (objects: " + (names.empty() ? std::string("none") : names) + ")";
}

bool has_object(const Composition& c, const std::string& name) {
  return std::any_of(c.objects.begin(), c.objects.end(),
                     [&](const SceneObject& o) { return o.name == name; });
}

bool is_held(const Composition& c, const std::string& name) {
  return std::any_of(c.attachments.begin(), c.attachments.end(),
                     [&](const Attachment& a) { return a.object == name; });
}

}  // namespace

WorldManager::WorldManager(sim::SimLoop& sim, std::filesystem::path mjcf_dir)
    : sim_(sim), base_(sim.scene()), mjcf_dir_(std::move(mjcf_dir)) {}

WorldManager::CompositionPtr WorldManager::published() const {
  std::lock_guard lock(published_mutex_);
  return composition_;
}

std::vector<SceneObject> WorldManager::added_objects() const { return published()->objects; }

void WorldManager::apply(const Composition& next,
                         std::map<std::string, std::vector<double>> placed) {
  const auto current = sim_.scene();
  model::ScenePtr scene;
  try {
    scene = compose_scene(base_->path, mjcf_dir_, next, current.get());
  } catch (const std::exception& error) {
    throw Error(ErrorCode::invalid_scene, error.what());
  }
  std::promise<Result<Done>> swapped;
  auto reply = swapped.get_future();
  sim_.replace_scene(scene, std::move(placed),
                     [&swapped](Result<Done> r) { swapped.set_value(std::move(r)); });
  const auto result = reply.get();
  if (!result.ok()) throw result.error();
  std::lock_guard lock(published_mutex_);
  composition_ = std::make_shared<const Composition>(next);
}

void WorldManager::check_new_object(const Composition& next, const mjModel& m,
                                    const SceneObject& object, bool replace_existing) const {
  const bool added = has_object(next, object.name);
  if (added && !replace_existing) {
    throw Error(ErrorCode::name_taken, "an object '" + object.name + "' exists already");
  }
  if (!added && (mj_name2id(&m, mjOBJ_BODY, object.name.c_str()) >= 0 ||
                 mj_name2id(&m, mjOBJ_GEOM, object.name.c_str()) >= 0 ||
                 mj_name2id(&m, mjOBJ_JOINT, object.name.c_str()) >= 0)) {
    throw Error(ErrorCode::name_taken, "'" + object.name + "' names a part of the scene already");
  }
  if (is_held(next, object.name)) {
    throw Error(ErrorCode::attached, "'" + object.name + "' is held; detach it first");
  }
}

void WorldManager::add_objects(std::vector<SceneObject> objects, bool replace_existing) {
  if (objects.size() > kMaxObjects) {
    throw Error(ErrorCode::out_of_range, "at most " + std::to_string(kMaxObjects) +
                                             " objects at once (got " +
                                             std::to_string(objects.size()) + ")");
  }
  std::lock_guard lock(change_mutex_);
  const auto state = sim_.latest();
  const mjModel& m = *state->scene->model;
  Composition next = *published();
  if (next.objects.size() + objects.size() > kMaxObjects * 4) {
    throw Error(ErrorCode::out_of_range,
                "the world holds at most " + std::to_string(kMaxObjects * 4) + " added objects");
  }
  for (auto& object : objects) {
    check_new_object(next, m, object, replace_existing);
    refuse_overlap_with_robot(*state, object);
    std::erase_if(next.objects, [&](const SceneObject& o) { return o.name == object.name; });
    next.objects.push_back(std::move(object));
  }
  apply(next, {});
}

void WorldManager::remove_object(const std::string& name) {
  std::lock_guard lock(change_mutex_);
  const Composition& current = *published();
  if (!has_object(current, name)) {
    const auto state = sim_.latest();
    if (mj_name2id(state->scene->model.get(), mjOBJ_BODY, name.c_str()) >= 0) {
      throw Error(ErrorCode::not_removable,
                  "'" + name + "' belongs to the scene file; only added objects can be removed");
    }
    throw Error(ErrorCode::unknown_object, "no object '" + name + "'" + known_objects(*state));
  }
  if (is_held(current, name)) {
    throw Error(ErrorCode::attached, "'" + name + "' is held; detach it first");
  }
  Composition next = current;
  std::erase_if(next.objects, [&](const SceneObject& o) { return o.name == name; });
  apply(next, {});
}

void WorldManager::attach(const std::string& object, const std::string& link,
                          const std::optional<std::vector<std::string>>& touch_links) {
  std::lock_guard lock(change_mutex_);
  const Composition& current = *published();
  const auto state = sim_.latest();
  const auto& scene = *state->scene;
  const mjModel& m = *scene.model;
  if (is_held(current, object))
    throw Error(ErrorCode::attached, "'" + object + "' is held already");
  const int body = mj_name2id(&m, mjOBJ_BODY, object.c_str());
  if (body <= 0) {
    throw Error(ErrorCode::unknown_object, "no object '" + object + "'" + known_objects(*state));
  }
  const auto world = body_pose(*state, body);
  if (!world) throw Error(ErrorCode::not_attachable, "'" + object + "' is part of the robot");
  if (!has_object(current, object) && free_joint_of(m, body).empty()) {
    throw Error(ErrorCode::not_attachable,
                "'" + object + "' is fixed in the scene; only free or added objects can be held");
  }
  const int link_index = scene.planning_robot->link_index(link);
  if (link_index < 0) throw Error(ErrorCode::unknown_link, "no robot link '" + link + "'");
  if (link != "link7") {
    throw Error(ErrorCode::not_attachable,
                "only the gripper (link7) holds objects; got link '" + link + "'");
  }
  refuse_out_of_grasp(*state, object);
  Attachment attachment;
  attachment.object = object;
  attachment.link = link;
  split(link_pose(*state, link_index).inverse() * *world, attachment.position,
        attachment.quaternion);
  attachment.touch_links =
      touch_links.value_or(link == "link7" ? std::vector<std::string>{"link7", "claw1", "claw2"}
                                           : std::vector<std::string>{link});
  for (const auto& touch : attachment.touch_links) {
    if (scene.planning_robot->link_index(touch) < 0) {
      throw Error(ErrorCode::unknown_link, "no robot link '" + touch + "' in touch_links");
    }
  }
  Composition next = current;
  next.attachments.push_back(attachment);
  apply(next, {});
}

void WorldManager::detach(const std::string& object) {
  std::lock_guard lock(change_mutex_);
  const Composition& current = *published();
  const auto it = std::find_if(current.attachments.begin(), current.attachments.end(),
                               [&](const Attachment& a) { return a.object == object; });
  if (it == current.attachments.end()) {
    throw Error(ErrorCode::not_attached, "'" + object + "' is not held");
  }
  const auto state = sim_.latest();
  const int link = state->scene->planning_robot->link_index(it->link);
  const Isometry world = link_pose(*state, link) * isometry(it->position, it->quaternion);
  Composition next = current;
  std::erase_if(next.attachments, [&](const Attachment& a) { return a.object == object; });
  std::map<std::string, std::vector<double>> placed;
  std::array<double, 3> p{};
  std::array<double, 4> q{};
  split(world, p, q);
  const std::vector<double> free_pose = {p[0], p[1], p[2], q[0], q[1], q[2], q[3]};
  if (auto added = std::find_if(next.objects.begin(), next.objects.end(),
                                [&](const SceneObject& o) { return o.name == object; });
      added != next.objects.end()) {
    added->position = p;  // an added object is rebuilt where it was let go
    added->quaternion = q;
    placed[object] = free_pose;
  } else {
    const int body = mj_name2id(base_->model.get(), mjOBJ_BODY, object.c_str());
    const std::string joint = body >= 0 ? free_joint_of(*base_->model, body) : "";
    if (!joint.empty()) placed[joint] = free_pose;  // a scene body gets its free joint back
  }
  apply(next, placed);
}

WorldDescription WorldManager::describe() const {
  const auto composition = published();
  const auto state = sim_.latest();
  const auto& scene = *state->scene;
  const mjModel& m = *scene.model;
  WorldDescription out;
  out.scene = scene.name;
  for (auto& object : world_objects(scene, *state)) {
    const int body = mj_name2id(&m, mjOBJ_BODY, object.name.c_str());
    const bool added = has_object(*composition, object.name);
    const bool dynamic = body > 0 && !free_joint_of(m, body).empty();
    out.objects.push_back({std::move(object), added, dynamic});
  }
  out.attached = composition->attachments;
  return out;
}

}  // namespace porthos::world
