#include "world/world_manager.hpp"

#include <future>

#include <Eigen/Geometry>

#include "motion/planning_scene_builder.hpp"
#include "porthos/planning/collision_checker.hpp"
#include "porthos/planning/kinematics.hpp"

namespace porthos::world {

namespace {

using Isometry = Eigen::Isometry3d;

Isometry isometry(const std::array<double, 3>& p, const std::array<double, 4>& wxyz) {
  Isometry t = Isometry::Identity();
  t.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  t.linear() = Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized().toRotationMatrix();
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
  return motion::base_pose(scene, state) *
         planning::link_pose(*scene.planning_robot, motion::joint_vector(scene, state), link);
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

nlohmann::json shape_json(const planning::Shape& s) {
  const Eigen::Quaterniond q(s.origin.linear());
  nlohmann::json out = {{"position", {s.origin.translation().x(), s.origin.translation().y(), s.origin.translation().z()}},
                        {"orientation", {q.x(), q.y(), q.z(), q.w()}}};
  switch (s.type) {
    case planning::Shape::Type::box:
      out["type"] = "box";
      out["size"] = {2 * s.size.x(), 2 * s.size.y(), 2 * s.size.z()};
      break;
    case planning::Shape::Type::cylinder:
      out["type"] = "cylinder";
      out["radius"] = s.size.x();
      out["length"] = 2 * s.size.y();
      break;
    case planning::Shape::Type::capsule:
      out["type"] = "capsule";
      out["radius"] = s.size.x();
      out["length"] = 2 * s.size.y();
      break;
    case planning::Shape::Type::sphere:
      out["type"] = "sphere";
      out["radius"] = s.size.x();
      break;
    case planning::Shape::Type::plane:
      out["type"] = "plane";
      break;
  }
  return out;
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
      *motion::build_planning_scene(state, nullptr, motion::attached_objects(*state.scene)));
  scene->objects = {planning_object(object)};
  planning::CollisionOptions options;
  options.octomap = false;
  options.self = false;
  planning::CollisionChecker checker(scene, options);
  const auto contacts = checker.contacts(scene->current, 1);
  if (contacts.empty()) return;
  const auto& c = contacts.front();
  const std::string robot_part = c.first.starts_with("object:") ? c.second : c.first;
  throw api::conflict("'" + object.name + "' would overlap the robot (" + robot_part +
                          ") where it stands now; place it clear of the robot",
                      "overlaps_robot");
}

nlohmann::json pose_json(const Isometry& t) {
  const Eigen::Quaterniond q(t.linear());
  return {{"position", {t.translation().x(), t.translation().y(), t.translation().z()}},
          {"orientation", {q.x(), q.y(), q.z(), q.w()}}};
}

}  // namespace

WorldManager::WorldManager(sim::SimLoop& sim, std::filesystem::path mjcf_dir)
    : sim_(sim), base_(sim.scene()), mjcf_dir_(std::move(mjcf_dir)) {}

bool WorldManager::is_added(const std::string& name) const {
  return std::any_of(composition_.objects.begin(), composition_.objects.end(),
                     [&](const SceneObject& o) { return o.name == name; });
}

std::vector<SceneObject> WorldManager::added_objects() const {
  std::lock_guard lock(mutex_);
  return composition_.objects;
}

void WorldManager::apply(const Composition& next,
                         std::map<std::string, std::vector<double>> placed) {
  const auto current = sim_.scene();
  sim::ScenePtr scene;
  try {
    scene = compose_scene(base_->path, mjcf_dir_, next, current.get());
  } catch (const std::exception& error) {
    throw api::unprocessable(error.what(), "invalid_scene");
  }
  std::promise<sim::CommandReply> swapped;
  auto reply = swapped.get_future();
  sim_.replace_scene(scene, std::move(placed),
                     [&swapped](sim::CommandReply r) { swapped.set_value(std::move(r)); });
  auto result = reply.get();
  if (result.error) throw *result.error;
  composition_ = next;
}

void WorldManager::add_objects(std::vector<SceneObject> objects, bool replace_existing) {
  std::lock_guard lock(mutex_);
  const auto state = sim_.latest();
  const mjModel& m = *state->scene->model;
  Composition next = composition_;
  for (auto& object : objects) {
    const bool added = std::any_of(next.objects.begin(), next.objects.end(),
                                   [&](const SceneObject& o) { return o.name == object.name; });
    if (added && !replace_existing) {
      throw api::conflict("an object '" + object.name + "' exists already", "name_taken");
    }
    if (!added && (mj_name2id(&m, mjOBJ_BODY, object.name.c_str()) >= 0 ||
                   mj_name2id(&m, mjOBJ_GEOM, object.name.c_str()) >= 0 ||
                   mj_name2id(&m, mjOBJ_JOINT, object.name.c_str()) >= 0)) {
      throw api::conflict("'" + object.name + "' names a part of the scene already", "name_taken");
    }
    for (const auto& a : next.attachments) {
      if (a.object == object.name) {
        throw api::conflict("'" + object.name + "' is held; detach it first", "attached");
      }
    }
    refuse_overlap_with_robot(*state, object);
    std::erase_if(next.objects, [&](const SceneObject& o) { return o.name == object.name; });
    next.objects.push_back(std::move(object));
  }
  apply(next, {});
}

void WorldManager::remove_object(const std::string& name) {
  std::lock_guard lock(mutex_);
  if (!is_added(name)) {
    const auto state = sim_.latest();
    if (mj_name2id(state->scene->model.get(), mjOBJ_BODY, name.c_str()) >= 0) {
      throw api::unprocessable("'" + name + "' belongs to the scene file; only added objects can be removed",
                               "not_removable");
    }
    throw api::not_found("no object '" + name + "'", "unknown_object");
  }
  for (const auto& a : composition_.attachments) {
    if (a.object == name) throw api::conflict("'" + name + "' is held; detach it first", "attached");
  }
  Composition next = composition_;
  std::erase_if(next.objects, [&](const SceneObject& o) { return o.name == name; });
  apply(next, {});
}

void WorldManager::attach(const std::string& object, const std::string& link,
                          std::optional<std::vector<std::string>> touch_links) {
  std::lock_guard lock(mutex_);
  const auto state = sim_.latest();
  const auto& scene = *state->scene;
  const mjModel& m = *scene.model;
  for (const auto& a : composition_.attachments) {
    if (a.object == object) throw api::conflict("'" + object + "' is held already", "attached");
  }
  const int body = mj_name2id(&m, mjOBJ_BODY, object.c_str());
  if (body <= 0) throw api::not_found("no object '" + object + "'", "unknown_object");
  const auto world = body_pose(*state, body);
  if (!world) throw api::unprocessable("'" + object + "' is part of the robot", "not_attachable");
  if (!is_added(object) && free_joint_of(m, body).empty()) {
    throw api::unprocessable("'" + object + "' is fixed in the scene; only free or added objects "
                             "can be held", "not_attachable");
  }
  const int link_index = scene.planning_robot->link_index(link);
  if (link_index < 0) throw api::unprocessable("no robot link '" + link + "'", "unknown_link");
  Attachment attachment;
  attachment.object = object;
  attachment.link = link;
  split(link_pose(*state, link_index).inverse() * *world, attachment.position,
        attachment.quaternion);
  attachment.touch_links = touch_links.value_or(
      link == "link7" ? std::vector<std::string>{"link7", "claw1", "claw2"}
                      : std::vector<std::string>{link});
  for (const auto& touch : attachment.touch_links) {
    if (scene.planning_robot->link_index(touch) < 0) {
      throw api::unprocessable("no robot link '" + touch + "' in touch_links", "unknown_link");
    }
  }
  Composition next = composition_;
  next.attachments.push_back(attachment);
  apply(next, {});
}

void WorldManager::detach(const std::string& object) {
  std::lock_guard lock(mutex_);
  const auto it = std::find_if(composition_.attachments.begin(), composition_.attachments.end(),
                               [&](const Attachment& a) { return a.object == object; });
  if (it == composition_.attachments.end()) {
    throw api::conflict("'" + object + "' is not held", "not_attached");
  }
  const auto state = sim_.latest();
  const int link = state->scene->planning_robot->link_index(it->link);
  const Isometry world = link_pose(*state, link) * isometry(it->position, it->quaternion);
  Composition next = composition_;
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

nlohmann::json WorldManager::describe() const {
  std::lock_guard lock(mutex_);
  const auto state = sim_.latest();
  const auto& scene = *state->scene;
  const mjModel& m = *scene.model;
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& object : motion::world_objects(scene, state ? *state : sim::StateSnapshot{})) {
    nlohmann::json shapes = nlohmann::json::array();
    for (const auto& s : object.shapes) shapes.push_back(shape_json(s));
    const int body = mj_name2id(&m, mjOBJ_BODY, object.name.c_str());
    objects.push_back({{"name", object.name},
                       {"source", is_added(object.name) ? "added" : "scene"},
                       {"dynamic", body > 0 && !free_joint_of(m, body).empty()},
                       {"pose", pose_json(object.pose)},
                       {"shapes", shapes}});
  }
  nlohmann::json held = nlohmann::json::array();
  for (const auto& a : composition_.attachments) {
    held.push_back({{"object", a.object},
                    {"link", a.link},
                    {"pose_in_link", pose_json(isometry(a.position, a.quaternion))},
                    {"touch_links", a.touch_links}});
  }
  return {{"scene", scene.name}, {"objects", objects}, {"attached", held}};
}

}  // namespace porthos::world
