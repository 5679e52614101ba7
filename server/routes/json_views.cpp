#include "routes/json_views.hpp"

#include <string>

namespace porthos::routes {

using nlohmann::json;

json pose2d_json(const planning::Pose2D& pose) {
  return {{"x", pose.x}, {"y", pose.y}, {"theta", pose.theta}};
}

namespace {

json twist_json(const planning::Twist2D& twist) { return {{"v", twist.v}, {"omega", twist.omega}}; }

json rate_json(const std::optional<double>& rtf) { return rtf ? json(*rtf) : json("max"); }

json isometry_json(const planning::Isometry& t) {
  const Eigen::Quaterniond q(t.linear());
  return {{"position", {t.translation().x(), t.translation().y(), t.translation().z()}},
          {"orientation", {q.x(), q.y(), q.z(), q.w()}}};
}

json shape_json(const planning::Shape& s) {
  json out = isometry_json(s.origin);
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

planning::Isometry isometry(const std::array<double, 3>& p, const std::array<double, 4>& wxyz) {
  planning::Isometry t = planning::Isometry::Identity();
  t.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  t.linear() =
      Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized().toRotationMatrix();
  return t;
}

// A world pose (orientation x y z w) as {"frame": "world", ...} and in base_link's frame (the
// frame of plan goals with "frame": "base"), from the snapshot's base pose.
std::pair<json, json> world_and_base_pose(const sim::StateSnapshot& s,
                                          const std::array<double, 3>& position,
                                          const std::array<double, 4>& xyzw) {
  json world = {{"frame", "world"}, {"position", position}, {"orientation", xyzw}};
  const std::size_t adr = s.scene->robot.base_qpos_adr();
  if (s.qpos.size() < adr + 7) return {world, nullptr};
  const planning::Isometry base =
      isometry({s.qpos[adr], s.qpos[adr + 1], s.qpos[adr + 2]},
               {s.qpos[adr + 3], s.qpos[adr + 4], s.qpos[adr + 5], s.qpos[adr + 6]});
  const planning::Isometry in_base =
      base.inverse() * isometry(position, {xyzw[3], xyzw[0], xyzw[1], xyzw[2]});
  json local = isometry_json(in_base);
  Eigen::Quaterniond q(in_base.linear());
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // the w >= 0 half, as the world pose
  local["orientation"] = {q.x(), q.y(), q.z(), q.w()};
  local["frame"] = "base";
  return {world, local};
}

json contacts_json(const std::vector<sim::RobotContact>& contacts) {
  json out = json::array();
  for (const auto& c : contacts)
    out.push_back({{"link", c.link}, {"with", c.with}, {"force", c.force}});
  return out;
}

}  // namespace

json control_json(const sim::StateSnapshot& s) {
  return {{"arm_mode", std::string(to_string(s.arm_mode))},
          {"slip_compensation", s.slip_compensation},
          {"watchdog_timeout", s.watchdog_timeout},
          {"odometry_heading", std::string(to_string(s.odometry_heading))}};
}

json world_json(const world::WorldDescription& world) {
  json objects = json::array();
  for (const auto& o : world.objects) {
    json shapes = json::array();
    for (const auto& s : o.object.shapes) shapes.push_back(shape_json(s));
    objects.push_back({{"name", o.object.name},
                       {"source", o.added ? "added" : "scene"},
                       {"dynamic", o.dynamic},
                       {"pose", isometry_json(o.object.pose)},
                       {"shapes", shapes}});
  }
  json held = json::array();
  for (const auto& a : world.attached) {
    held.push_back({{"object", a.object},
                    {"link", a.link},
                    {"pose_in_link", isometry_json(isometry(a.position, a.quaternion))},
                    {"touch_links", a.touch_links}});
  }
  return {{"scene", world.scene}, {"objects", objects}, {"attached", held}};
}

namespace {

json end_effector_json(const sim::StateSnapshot& s) {
  auto [world, base] = world_and_base_pose(s, s.end_effector_position, s.end_effector_orientation);
  return {{"link", "link7"}, {"pose", world}, {"pose_base", base}};
}

// The tool centre point between the finger pads (site gripper_tcp): what grasps put on the object.
json tcp_json(const sim::StateSnapshot& s) {
  auto [world, base] = world_and_base_pose(s, s.tcp_position, s.tcp_orientation);
  world["pose_base"] = base;
  return world;
}

}  // namespace

json state_json(const sim::StateSnapshot& s, const model::Scene& scene) {
  json joints = json::object();
  const auto& layout = scene.robot.joints();
  for (std::size_t i = 0; i < layout.size() && i < s.joints.size(); ++i) {
    const auto& j = s.joints[i];
    joints[layout[i].name] = {{"position", j.position},
                              {"velocity", j.velocity},
                              {"effort", j.effort},
                              {"target", j.target},
                              {"reference", j.reference}};
  }
  const auto& cmd = s.base_command;
  json command = {{"v", cmd.commanded.v},
                  {"omega", cmd.commanded.omega},
                  {"reference", twist_json(cmd.reference)},
                  {"active", cmd.active},
                  {"has_duration", cmd.has_duration},
                  {"expires_at", cmd.expires_at},
                  {"last_stop", cmd.last_stop}};
  json odometry = pose2d_json(s.odometry);
  odometry["heading_source"] = std::string(to_string(s.odometry_heading));
  const double target_opening = layout.size() > scene.robot.claw_left_index()
                                    ? s.joints[scene.robot.claw_right_index()].target -
                                          s.joints[scene.robot.claw_left_index()].target
                                    : 0.0;
  json gripper = {{"opening", s.gripper_opening},
                  {"target_opening", target_opening},
                  {"force", s.grip_force},
                  {"tcp", tcp_json(s)},
                  {"closing", s.gripper_closing},
                  {"grasped", s.grasped},
                  {"holding", s.holding.empty() ? json(nullptr) : json(s.holding)}};
  json& fingers = gripper["fingers"];
  for (std::size_t f = 0; f < s.fingers.size(); ++f) {
    const auto& finger = s.fingers[f];
    fingers[f == 0 ? "right" : "left"] = {
        {"touching", finger.touching.empty() ? json(nullptr) : json(finger.touching)},
        {"normal_force", finger.normal_force},
        {"pressing", finger.pressing}};
  }
  return {
      {"sim_time", s.sim_time},
      {"step", s.step},
      {"real_time_factor", s.real_time_factor},
      {"rtf", rate_json(s.requested_rtf)},
      {"paused", s.paused},
      {"base",
       {{"pose", pose2d_json(s.base_pose)},
        {"height", s.base_height},
        {"twist", twist_json(s.base_twist)},
        {"odometry", odometry},
        {"command", command},
        {"slip_factor", {{"v", s.slip_factor_v}, {"omega", s.slip_factor_omega}}}}},
      {"joints", joints},
      {"gripper", std::move(gripper)},
      {"end_effector", end_effector_json(s)},
      {"contacts", contacts_json(s.contacts)},
      {"control", control_json(s)},
      {"instability_resets", s.instability_resets},
  };
}

namespace {

// Where the tool centre point (the grasp frame) sits on its link: the point between the pads.
json tcp_frame_json(const mjModel& m, const model::RobotLayout& robot) {
  const int site = robot.tcp_site();
  const mjtNum* q = m.site_quat + 4 * site;
  return {{"site", mj_id2name(&m, mjOBJ_SITE, site)},
          {"link", mj_id2name(&m, mjOBJ_BODY, m.site_bodyid[site])},
          {"position", {m.site_pos[3 * site], m.site_pos[3 * site + 1], m.site_pos[3 * site + 2]}},
          {"orientation", {q[1], q[2], q[3], q[0]}}};
}

}  // namespace

json robot_json(const model::Scene& scene) {
  const mjModel& m = *scene.model;
  const auto& robot = scene.robot;
  json joints = json::array();
  for (const auto& j : robot.joints()) {
    joints.push_back({{"name", j.name},
                      {"type", j.prismatic ? "prismatic" : "revolute"},
                      {"group", j.group == model::JointGroup::arm ? "arm" : "gripper"},
                      {"lower", j.lower},
                      {"upper", j.upper},
                      {"effort", j.effort},
                      {"velocity", j.velocity},
                      {"acceleration", j.acceleration}});
  }
  json wheels = json::array();
  for (const auto& w : robot.wheels()) {
    wheels.push_back(
        {{"name", w.name}, {"side", w.left ? "left" : "right"}, {"torque_limit", w.torque_limit}});
  }
  json links = json::array();
  for (int body : robot.bodies()) {
    const int parent = m.body_parentid[body];
    links.push_back(
        {{"name", mj_id2name(&m, mjOBJ_BODY, body)},
         {"parent", body == robot.base_body() ? "world" : mj_id2name(&m, mjOBJ_BODY, parent)},
         {"mass", m.body_mass[body]}});
  }
  json cameras = json::array();
  for (int c = 0; c < m.ncam; ++c) {
    const char* name = mj_id2name(&m, mjOBJ_CAMERA, c);
    cameras.push_back({{"name", name != nullptr ? name : ""},
                       {"body", mj_id2name(&m, mjOBJ_BODY, m.cam_bodyid[c])},
                       {"fovy", m.cam_fovy[c]},
                       {"width", 640},
                       {"height", 480}});
  }
  json keyframes = json::array();
  for (int k = 0; k < m.nkey; ++k) {
    const char* name = mj_id2name(&m, mjOBJ_KEY, k);
    if (name != nullptr) keyframes.push_back(name);
  }
  const auto& drive = robot.drive();
  const auto& limits = robot.drive_limits();
  return {
      {"name", "porthos"},
      {"scene", scene.name},
      {"timestep", m.opt.timestep},
      {"joints", joints},
      {"links", links},
      {"cameras", cameras},
      {"keyframes", keyframes},
      {"end_effector", "link7"},
      {"gripper",
       {{"max_opening", robot.max_gripper_opening()}, {"tcp", tcp_frame_json(m, robot)}}},
      {"base",
       {{"wheel_radius", drive.wheel_radius},
        {"wheel_separation", drive.wheel_separation},
        {"wheels", wheels},
        {"limits",
         {{"v", limits.max_v},
          {"omega", limits.max_omega},
          {"linear_acceleration", limits.max_accel},
          {"angular_acceleration", limits.max_alpha}}}}},
  };
}

}  // namespace porthos::routes
