#include "porthos/planning/robot_model_mujoco.hpp"

#include <sstream>
#include <stdexcept>
#include <string>

namespace porthos::planning {

namespace {

Isometry pose(const mjtNum* pos, const mjtNum* quat) {
  Isometry t = Isometry::Identity();
  t.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  t.linear() =
      Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).normalized().toRotationMatrix();
  return t;
}

std::string custom_text(const mjModel& model, const std::string& name) {
  const int id = mj_name2id(&model, mjOBJ_TEXT, name.c_str());
  if (id < 0) return {};
  return std::string(model.text_data + model.text_adr[id], model.text_size[id] - 1);
}

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

bool in_subtree(const mjModel& model, int body, int root) {
  for (int b = body; b > 0; b = model.body_parentid[b]) {
    if (b == root) return true;
  }
  return body == root;
}

}  // namespace

double mujoco_numeric(const mjModel& model, std::string_view name, double fallback) {
  const int id = mj_name2id(&model, mjOBJ_NUMERIC, std::string(name).c_str());
  if (id < 0 || model.numeric_size[id] < 1) return fallback;
  return model.numeric_data[model.numeric_adr[id]];
}

double default_acceleration_limit(std::string_view joint) {
  if (joint.starts_with("claw")) return 0.1;
  if (joint.starts_with("wrist")) return 8.0;
  return 4.0;
}

namespace {

// The body's joint (at most one, not free) as a planning variable of `link`.
void read_joint(const mjModel& model, int b, Link& link, std::vector<Variable>& variables,
                int link_index) {
  for (int j = model.body_jntadr[b]; j >= 0 && j < model.body_jntadr[b] + model.body_jntnum[b];
       ++j) {
    const int type = model.jnt_type[j];
    if (type == mjJNT_FREE) continue;  // the base's free joint: the root moves as a whole
    if (type == mjJNT_BALL) throw std::runtime_error("ball joints are not supported");
    if (Eigen::Vector3d(model.jnt_pos + 3 * j).norm() > 1e-9) {
      throw std::runtime_error("joint axes must pass through their body's origin");
    }
    Variable variable;
    variable.name = mj_id2name(&model, mjOBJ_JOINT, j);
    variable.link = link_index;
    auto& limits = variable.limits;
    limits.bounded = model.jnt_limited[j];
    limits.lower = limits.bounded ? model.jnt_range[2 * j] : -1e9;
    limits.upper = limits.bounded ? model.jnt_range[2 * j + 1] : 1e9;
    limits.velocity =
        mujoco_numeric(model, "velocity_limit/" + variable.name, limits.bounded ? 1.0 : 20.0);
    limits.acceleration = mujoco_numeric(model, "acceleration_limit/" + variable.name,
                                         default_acceleration_limit(variable.name));
    for (int a = 0; a < model.nu; ++a) {
      if (model.actuator_trntype[a] == mjTRN_JOINT && model.actuator_trnid[2 * a] == j) {
        limits.effort = model.actuator_ctrlrange[2 * a + 1];
      }
    }
    link.joint_name = variable.name;
    link.joint_type = type == mjJNT_SLIDE ? JointType::prismatic
                      : limits.bounded    ? JointType::revolute
                                          : JointType::continuous;
    link.axis = Eigen::Vector3d(model.jnt_axis + 3 * j).normalized();
    link.variable = static_cast<int>(variables.size());
    variables.push_back(variable);
    return;  // one joint per body (checked by the RobotModel's users)
  }
}

// Geom g as a collision shape (primitives only).
Shape read_shape(const mjModel& model, int g, const std::string& link_name) {
  Shape shape;
  const char* name = mj_id2name(&model, mjOBJ_GEOM, g);
  shape.name = name != nullptr ? name : link_name;
  shape.origin = pose(model.geom_pos + 3 * g, model.geom_quat + 4 * g);
  const mjtNum* s = model.geom_size + 3 * g;
  switch (model.geom_type[g]) {
    case mjGEOM_BOX:
      shape.type = Shape::Type::box;
      shape.size = {s[0], s[1], s[2]};
      break;
    case mjGEOM_CYLINDER:
      shape.type = Shape::Type::cylinder;
      shape.size = {s[0], s[1], 0};
      break;
    case mjGEOM_CAPSULE:
      shape.type = Shape::Type::capsule;
      shape.size = {s[0], s[1], 0};
      break;
    case mjGEOM_SPHERE:
      shape.type = Shape::Type::sphere;
      shape.size = {s[0], 0, 0};
      break;
    default:
      throw std::runtime_error("geom '" + shape.name +
                               "': only boxes, cylinders, capsules and spheres are supported");
  }
  return shape;
}

// Groups from the model's custom text "group/<name>": joint names.
std::map<std::string, std::vector<int>> read_groups(const mjModel& model,
                                                    const std::vector<Variable>& variables) {
  std::map<std::string, std::vector<int>> groups;
  for (int t = 0; t < model.ntext; ++t) {
    const std::string name = mj_id2name(&model, mjOBJ_TEXT, t);
    if (!name.starts_with("group/")) continue;
    std::vector<int> members;
    for (const auto& joint : words(custom_text(model, name))) {
      const auto it = std::find_if(variables.begin(), variables.end(),
                                   [&](const Variable& v) { return v.name == joint; });
      if (it == variables.end()) {
        throw std::runtime_error(name + " names an unknown joint '" + joint + "'");
      }
      members.push_back(static_cast<int>(it - variables.begin()));
    }
    groups[name.substr(6)] = members;
  }
  return groups;
}

}  // namespace

RobotModel robot_model_from_mujoco(const mjModel& model, std::string_view root_body,
                                   const std::set<std::string>& skip) {
  const int root = mj_name2id(&model, mjOBJ_BODY, std::string(root_body).c_str());
  if (root < 0) throw std::runtime_error("model has no body '" + std::string(root_body) + "'");
  std::vector<Link> links;
  std::vector<Variable> variables;
  std::vector<int> link_of_body(model.nbody, -1);
  std::vector<bool> skipped(model.nbody, false);
  for (int b = root; b < model.nbody; ++b) {  // MuJoCo orders bodies parents first
    if (!in_subtree(model, b, root)) continue;
    skipped[b] = skip.count(mj_id2name(&model, mjOBJ_BODY, b)) != 0 ||
                 (b != root && skipped[model.body_parentid[b]]);
    if (skipped[b]) continue;
    Link link;
    link.name = mj_id2name(&model, mjOBJ_BODY, b);
    link.parent = b == root ? -1 : link_of_body[model.body_parentid[b]];
    link.origin =
        b == root ? Isometry::Identity() : pose(model.body_pos + 3 * b, model.body_quat + 4 * b);
    link.inertial.mass = model.body_mass[b];
    link.inertial.origin = pose(model.body_ipos + 3 * b, model.body_iquat + 4 * b);
    link.inertial.principal = Eigen::Vector3d(model.body_inertia + 3 * b);
    read_joint(model, b, link, variables, static_cast<int>(links.size()));
    if (link.joint_name.empty() && b != root) link.joint_name = link.name + "_fixed";
    for (int g = model.body_geomadr[b]; g >= 0 && g < model.body_geomadr[b] + model.body_geomnum[b];
         ++g) {
      if (model.geom_contype[g] == 0 && model.geom_conaffinity[g] == 0) continue;  // visual only
      link.shapes.push_back(read_shape(model, g, link.name));
    }
    link_of_body[b] = static_cast<int>(links.size());
    links.push_back(std::move(link));
  }
  auto groups = read_groups(model, variables);
  const auto end_effector = words(custom_text(model, "end_effector"));
  return RobotModel("porthos", std::move(links), std::move(variables), std::move(groups),
                    end_effector.empty() ? std::string(root_body) : end_effector.front());
}

}  // namespace porthos::planning
