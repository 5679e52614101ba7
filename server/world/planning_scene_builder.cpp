#include "world/planning_scene_builder.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace porthos::world {

namespace {

planning::Isometry pose_of(const mjtNum* pos, const mjtNum* quat) {
  planning::Isometry t = planning::Isometry::Identity();
  t.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  t.linear() =
      Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).normalized().toRotationMatrix();
  return t;
}

std::optional<planning::Shape> shape_of(const mjModel& m, int g) {
  planning::Shape shape;
  const mjtNum* s = m.geom_size + 3 * g;
  switch (m.geom_type[g]) {
    case mjGEOM_BOX:
      shape.type = planning::Shape::Type::box;
      shape.size = {s[0], s[1], s[2]};
      break;
    case mjGEOM_CYLINDER:
      shape.type = planning::Shape::Type::cylinder;
      shape.size = {s[0], s[1], 0};
      break;
    case mjGEOM_CAPSULE:
      shape.type = planning::Shape::Type::capsule;
      shape.size = {s[0], s[1], 0};
      break;
    case mjGEOM_SPHERE:
      shape.type = planning::Shape::Type::sphere;
      shape.size = {s[0], 0, 0};
      break;
    case mjGEOM_PLANE:
      shape.type = planning::Shape::Type::plane;
      break;
    default:
      return std::nullopt;  // meshes, height fields: not known to the planners
  }
  shape.origin = pose_of(m.geom_pos + 3 * g, m.geom_quat + 4 * g);
  const char* name = mj_id2name(&m, mjOBJ_GEOM, g);
  shape.name = name != nullptr ? name : "";
  return shape;
}

}  // namespace

planning::JointVector joint_vector(const model::Scene& scene, const sim::StateSnapshot& state) {
  planning::JointVector q(scene.variable_qpos.size());
  for (std::size_t v = 0; v < q.size(); ++v) q[v] = state.qpos.at(scene.variable_qpos[v]);
  return q;
}

planning::Isometry base_pose(const model::Scene& scene, const sim::StateSnapshot& state) {
  const double* q = state.qpos.data() + scene.robot.base_qpos_adr();
  return pose_of(q, q + 3);
}

std::vector<planning::WorldObject> world_objects(const model::Scene& scene,
                                                 const sim::StateSnapshot& state) {
  const mjModel& m = *scene.model;
  std::vector<planning::WorldObject> objects;
  for (const auto& body : state.world_bodies) {
    const planning::Isometry pose = pose_of(body.position.data(), body.quaternion.data());
    const int first = m.body_geomadr[body.body];
    const int count = m.body_geomnum[body.body];
    if (body.body == 0) {
      // The world body's geoms are separate things (floor, walls): one object each.
      for (int g = first; g < first + count; ++g) {
        if (m.geom_contype[g] == 0 && m.geom_conaffinity[g] == 0) continue;
        if (auto shape = shape_of(m, g)) {
          planning::WorldObject object{
              shape->name.empty() ? "geom" + std::to_string(g) : shape->name, pose, {*shape}};
          objects.push_back(std::move(object));
        }
      }
      continue;
    }
    planning::WorldObject object{mj_id2name(&m, mjOBJ_BODY, body.body), pose, {}};
    for (int g = first; g < first + count; ++g) {
      if (m.geom_contype[g] == 0 && m.geom_conaffinity[g] == 0) continue;
      if (auto shape = shape_of(m, g)) object.shapes.push_back(*shape);
    }
    if (!object.shapes.empty()) objects.push_back(std::move(object));
  }
  return objects;
}

std::vector<planning::AttachedObject> attached_objects(const model::Scene& scene) {
  const mjModel& m = *scene.model;
  const auto& robot = *scene.planning_robot;
  std::vector<planning::AttachedObject> out;
  for (const auto& held : scene.attached) {
    const int body = mj_name2id(&m, mjOBJ_BODY, held.name.c_str());
    if (body < 0) continue;
    planning::AttachedObject object;
    object.name = held.name;
    object.link = robot.link_index(held.link);
    object.link_to_object = pose_of(m.body_pos + 3 * body, m.body_quat + 4 * body);
    for (int g = m.body_geomadr[body]; g < m.body_geomadr[body] + m.body_geomnum[body]; ++g) {
      if (auto shape = shape_of(m, g)) object.shapes.push_back(*shape);
    }
    for (const auto& touch : held.touch_links) {
      if (const int link = robot.link_index(touch); link >= 0) object.touch_links.push_back(link);
    }
    if (object.link >= 0) out.push_back(std::move(object));
  }
  return out;
}

std::optional<planning::AttachedObject> grasped_object(const model::Scene& scene,
                                                       const sim::StateSnapshot& state) {
  if (state.held_body <= 0) return std::nullopt;
  const mjModel& m = *scene.model;
  const auto& robot = *scene.planning_robot;
  const auto body = std::find_if(state.world_bodies.begin(), state.world_bodies.end(),
                                 [&](const sim::BodyPose& b) { return b.body == state.held_body; });
  const int link = robot.link_index("link7");
  if (body == state.world_bodies.end() || link < 0) return std::nullopt;
  planning::Isometry link_pose = planning::Isometry::Identity();
  const auto& p = state.end_effector_position;
  const auto& q = state.end_effector_orientation;  // x y z w
  link_pose.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  link_pose.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
  planning::AttachedObject object;
  const char* name = mj_id2name(&m, mjOBJ_BODY, state.held_body);
  object.name = name != nullptr ? name : "object";
  object.link = link;
  object.link_to_object =
      link_pose.inverse() * pose_of(body->position.data(), body->quaternion.data());
  const int first = m.body_geomadr[state.held_body];
  for (int g = first; g < first + m.body_geomnum[state.held_body]; ++g) {
    if (m.geom_contype[g] == 0 && m.geom_conaffinity[g] == 0) continue;  // visual only
    if (auto shape = shape_of(m, g)) object.shapes.push_back(*shape);
  }
  for (const char* touch : {"link7", "claw1", "claw2"}) {
    if (const int l = robot.link_index(touch); l >= 0) object.touch_links.push_back(l);
  }
  return object;
}

planning::PlanningScenePtr build_planning_scene(const sim::StateSnapshot& state,
                                                std::shared_ptr<const octomap::OcTree> octree,
                                                std::vector<planning::AttachedObject> attached) {
  if (!state.scene) throw std::invalid_argument("snapshot without a scene");
  const model::Scene& scene = *state.scene;
  auto out = std::make_shared<planning::PlanningScene>();
  out->robot = scene.planning_robot;
  out->acm = scene.acm;
  out->current = joint_vector(scene, state);
  out->base_pose = base_pose(scene, state);
  out->objects = world_objects(scene, state);
  out->octree = std::move(octree);
  out->attached = attached_objects(scene);
  if (auto held = grasped_object(scene, state)) {
    // It moves with the gripper now, not with the world.
    std::erase_if(out->objects,
                  [&](const planning::WorldObject& o) { return o.name == held->name; });
    out->attached.push_back(std::move(*held));
  }
  out->attached.insert(out->attached.end(), attached.begin(), attached.end());
  return out;
}

}  // namespace porthos::world
