#include "routes/foxglove_messages.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "routes/foxglove_images.hpp"

namespace porthos::routes {

using nlohmann::json;

// Rounded to the nanosecond once, as the Message Data header is (2 ms steps summed land just
// under whole seconds: rounding the fraction alone would lose the carry).
json foxglove_time(double seconds) {
  const auto ns = std::llround(std::max(seconds, 0.0) * 1e9);
  return {{"sec", ns / 1000000000}, {"nsec", ns % 1000000000}};
}

json foxglove_time_schema() {
  return {{"type", "object"},
          {"properties",
           {{"sec", {{"type", "integer"}, {"minimum", 0}}},
            {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}}};
}

namespace {

std::string dump(const json& value) {
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string body_name(const mjModel& model, int body) {
  const char* name = mj_id2name(&model, mjOBJ_BODY, body);
  return name != nullptr && *name != '\0' ? name : "body" + std::to_string(body);
}

json vec3(const mjtNum* v) { return {{"x", v[0]}, {"y", v[1]}, {"z", v[2]}}; }
// MuJoCo's w x y z to Foxglove's x y z w.
json quat(const mjtNum* q) { return {{"x", q[1]}, {"y", q[2]}, {"z", q[3]}, {"w", q[0]}}; }

json transform(double t, const std::string& parent, const std::string& child, const mjtNum* pos,
               const mjtNum* q) {
  return {{"timestamp", foxglove_time(t)},
          {"parent_frame_id", parent},
          {"child_frame_id", child},
          {"translation", vec3(pos)},
          {"rotation", quat(q)}};
}

// Pose of `child` in `parent`'s frame from both world poses.
void relative(const mjtNum* parent_pos, const mjtNum* parent_quat, const mjtNum* child_pos,
              const mjtNum* child_quat, mjtNum* pos, mjtNum* q) {
  mjtNum inverse[4];
  mju_negQuat(inverse, parent_quat);
  mjtNum delta[3];
  mju_sub3(delta, child_pos, parent_pos);
  mju_rotVecQuat(pos, delta, inverse);
  mju_mulQuat(q, inverse, child_quat);
}

json color(const mjModel& model, int geom) {
  const float* rgba = model.geom_matid[geom] >= 0 ? model.mat_rgba + 4 * model.geom_matid[geom]
                                                  : model.geom_rgba + 4 * geom;
  return {{"r", rgba[0]}, {"g", rgba[1]}, {"b", rgba[2]}, {"a", rgba[3]}};
}

json pose(const mjtNum* pos, const mjtNum* q) {
  return {{"position", vec3(pos)}, {"orientation", quat(q)}};
}

json size(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }

// A geom as Foxglove primitives, added to `entity`'s lists.
void add_geom(const mjModel& model, int g, json& entity) {
  const mjtNum* s = model.geom_size + 3 * g;
  const mjtNum* pos = model.geom_pos + 3 * g;
  const mjtNum* q = model.geom_quat + 4 * g;
  switch (model.geom_type[g]) {
    case mjGEOM_BOX:
      entity["cubes"].push_back({{"pose", pose(pos, q)},
                                 {"size", size(2 * s[0], 2 * s[1], 2 * s[2])},
                                 {"color", color(model, g)}});
      break;
    case mjGEOM_PLANE: {
      const double x = s[0] > 0 ? 2 * s[0] : 20.0;  // 0: infinite
      const double y = s[1] > 0 ? 2 * s[1] : 20.0;
      entity["cubes"].push_back(
          {{"pose", pose(pos, q)}, {"size", size(x, y, 0.001)}, {"color", color(model, g)}});
      break;
    }
    case mjGEOM_SPHERE:
    case mjGEOM_ELLIPSOID: {
      const bool sphere = model.geom_type[g] == mjGEOM_SPHERE;  // one radius for all axes
      entity["spheres"].push_back(
          {{"pose", pose(pos, q)},
           {"size", size(2 * s[0], 2 * s[sphere ? 0 : 1], 2 * s[sphere ? 0 : 2])},
           {"color", color(model, g)}});
      break;
    }
    case mjGEOM_CYLINDER:
    case mjGEOM_CAPSULE: {
      const double length = 2 * s[1] + (model.geom_type[g] == mjGEOM_CAPSULE ? 2 * s[0] : 0.0);
      entity["cylinders"].push_back({{"pose", pose(pos, q)},
                                     {"size", size(2 * s[0], 2 * s[0], length)},
                                     {"bottom_scale", 1.0},
                                     {"top_scale", 1.0},
                                     {"color", color(model, g)}});
      break;
    }
    case mjGEOM_MESH: {
      // The mesh's bounding box: its vertices are in the geom's frame (MuJoCo centres them).
      const int mesh = model.geom_dataid[g];
      if (mesh < 0) break;
      mjtNum low[3] = {1e9, 1e9, 1e9};
      mjtNum high[3] = {-1e9, -1e9, -1e9};
      const float* v = model.mesh_vert + 3 * model.mesh_vertadr[mesh];
      for (int k = 0; k < model.mesh_vertnum[mesh]; ++k) {
        for (int a = 0; a < 3; ++a) {
          low[a] = std::min<mjtNum>(low[a], v[3 * k + a]);
          high[a] = std::max<mjtNum>(high[a], v[3 * k + a]);
        }
      }
      mjtNum centre_local[3] = {(low[0] + high[0]) / 2, (low[1] + high[1]) / 2,
                                (low[2] + high[2]) / 2};
      mjtNum centre[3];
      mju_rotVecQuat(centre, centre_local, q);
      mju_addTo3(centre, pos);
      entity["cubes"].push_back(
          {{"pose", pose(centre, q)},
           {"size", size(high[0] - low[0], high[1] - low[1], high[2] - low[2])},
           {"color", color(model, g)}});
      break;
    }
    default:
      break;
  }
}

json empty_entity(double t, const std::string& frame, const std::string& id) {
  json entity = {
      {"timestamp", foxglove_time(t)},         {"frame_id", frame},    {"id", id},
      {"lifetime", {{"sec", 0}, {"nsec", 0}}}, {"frame_locked", true}, {"metadata", json::array()}};
  for (const char* list :
       {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"}) {
    entity[list] = json::array();
  }
  return entity;
}

constexpr const char* kVector3Schema =
    R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},)"
    R"("z":{"type":"number"}}})";
constexpr const char* kQuaternionSchema =
    R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},)"
    R"("z":{"type":"number"},"w":{"type":"number"}}})";
constexpr const char* kColorSchema =
    R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},)"
    R"("b":{"type":"number"},"a":{"type":"number"}}})";

json parsed(const char* text) { return json::parse(text); }

json frame_transform_schema() {
  return {{"type", "object"},
          {"properties",
           {{"timestamp", foxglove_time_schema()},
            {"parent_frame_id", {{"type", "string"}}},
            {"child_frame_id", {{"type", "string"}}},
            {"translation", parsed(kVector3Schema)},
            {"rotation", parsed(kQuaternionSchema)}}}};
}

json pose_schema() {
  return {{"type", "object"},
          {"properties",
           {{"position", parsed(kVector3Schema)}, {"orientation", parsed(kQuaternionSchema)}}}};
}

json primitive_schema(bool cylinder) {
  json properties = {
      {"pose", pose_schema()}, {"size", parsed(kVector3Schema)}, {"color", parsed(kColorSchema)}};
  if (cylinder) {
    properties["bottom_scale"] = {{"type", "number"}};
    properties["top_scale"] = {{"type", "number"}};
  }
  return {{"type", "object"}, {"properties", properties}};
}

json scene_update_schema() {
  json entity = {{"type", "object"},
                 {"properties",
                  {{"timestamp", foxglove_time_schema()},
                   {"frame_id", {{"type", "string"}}},
                   {"id", {{"type", "string"}}},
                   {"lifetime", foxglove_time_schema()},
                   {"frame_locked", {{"type", "boolean"}}},
                   {"metadata", {{"type", "array"}}},
                   {"arrows", {{"type", "array"}}},
                   {"cubes", {{"type", "array"}, {"items", primitive_schema(false)}}},
                   {"spheres", {{"type", "array"}, {"items", primitive_schema(false)}}},
                   {"cylinders", {{"type", "array"}, {"items", primitive_schema(true)}}},
                   {"lines", {{"type", "array"}}},
                   {"triangles", {{"type", "array"}}},
                   {"texts", {{"type", "array"}}},
                   {"models", {{"type", "array"}}}}}};
  json deletion = {{"type", "object"},
                   {"properties",
                    {{"timestamp", foxglove_time_schema()},
                     {"type", {{"type", "integer"}}},
                     {"id", {{"type", "string"}}}}}};
  return {{"type", "object"},
          {"properties",
           {{"deletions", {{"type", "array"}, {"items", deletion}}},
            {"entities", {{"type", "array"}, {"items", entity}}}}}};
}

json joint_state_schema() {
  const json numbers = {{"type", "array"}, {"items", {{"type", "number"}}}};
  return {{"type", "object"},
          {"properties",
           {{"timestamp", foxglove_time_schema()},
            {"name", {{"type", "array"}, {"items", {{"type", "string"}}}}},
            {"position", numbers},
            {"velocity", numbers},
            {"effort", numbers},
            {"target", numbers}}}};
}

json job_event_schema() {
  return {{"type", "object"},
          {"properties",
           {{"timestamp", foxglove_time_schema()},
            {"event", {{"type", "string"}}},
            {"job", {{"type", "object"}, {"description", "the job, as GET /v1/jobs lists it"}}}}}};
}

}  // namespace

const std::vector<FoxgloveChannel>& foxglove_channels() {
  static const std::vector<FoxgloveChannel> channels = [] {
    const json transforms = {
        {"type", "object"},
        {"properties", {{"transforms", {{"type", "array"}, {"items", frame_transform_schema()}}}}}};
    return std::vector<FoxgloveChannel>{
        {kTfChannel, "/tf", "foxglove.FrameTransforms", dump(transforms)},
        {kJointStatesChannel, "/joint_states", "porthos.JointState", dump(joint_state_schema())},
        {kSceneChannel, "/scene", "foxglove.SceneUpdate", dump(scene_update_schema())},
        {kOctomapChannel, "/octomap", "foxglove.SceneUpdate", dump(scene_update_schema())},
        {kJobsChannel, "/jobs", "porthos.JobEvent", dump(job_event_schema())},
        {kKinectRgbChannel, "/kinect/rgb", "foxglove.RawImage", raw_image_schema()},
        {kKinectDepthChannel, "/kinect/depth", "foxglove.RawImage", raw_image_schema()},
        {kKinectCalibrationChannel, "/kinect/calibration", "foxglove.CameraCalibration",
         camera_calibration_schema()},
    };
  }();
  return channels;
}

std::string transforms_json(const sim::StateSnapshot& snapshot, const mjModel& model,
                            const mjData& posed) {
  const double t = snapshot.sim_time;
  json transforms = json::array();
  mjtNum pos[3];
  mjtNum q[4];
  for (int b = 1; b < model.nbody; ++b) {
    const int parent = model.body_parentid[b];
    relative(posed.xpos + 3 * parent, posed.xquat + 4 * parent, posed.xpos + 3 * b,
             posed.xquat + 4 * b, pos, q);
    transforms.push_back(transform(t, body_name(model, parent), body_name(model, b), pos, q));
  }
  const int camera = snapshot.scene->robot.kinect_camera();
  if (camera >= 0) {
    const int body = model.cam_bodyid[camera];
    transforms.push_back(transform(t, body_name(model, body), "kinect", model.cam_pos + 3 * camera,
                                   model.cam_quat + 4 * camera));
    const mjtNum zero[3] = {0, 0, 0};
    const mjtNum flip[4] = {0, 1, 0, 0};  // half a turn about x: -z forward, y up -> z, y down
    transforms.push_back(transform(t, "kinect", "kinect_optical", zero, flip));
  }
  return dump({{"transforms", transforms}});
}

std::string joint_states_json(const sim::StateSnapshot& snapshot) {
  json out = {{"timestamp", foxglove_time(snapshot.sim_time)}};
  json names = json::array(), position = json::array(), velocity = json::array(),
       effort = json::array(), target = json::array();
  const auto& joints = snapshot.scene->robot.joints();
  for (std::size_t k = 0; k < snapshot.joints.size() && k < joints.size(); ++k) {
    names.push_back(joints[k].name);
    position.push_back(snapshot.joints[k].position);
    velocity.push_back(snapshot.joints[k].velocity);
    effort.push_back(snapshot.joints[k].effort);
    target.push_back(snapshot.joints[k].target);
  }
  out["name"] = names;
  out["position"] = position;
  out["velocity"] = velocity;
  out["effort"] = effort;
  out["target"] = target;
  return dump(out);
}

std::string scene_update_json(const sim::StateSnapshot& snapshot, const mjModel& model,
                              const std::vector<std::array<double, 3>>& plan_path) {
  json entities = json::array();
  if (!plan_path.empty()) {
    json entity = empty_entity(snapshot.sim_time, "world", "plan");
    json points = json::array();
    for (const auto& p : plan_path) points.push_back({{"x", p[0]}, {"y", p[1]}, {"z", p[2]}});
    const mjtNum origin[3] = {0, 0, 0};
    const mjtNum identity[4] = {1, 0, 0, 0};
    entity["frame_locked"] = false;
    entity["lines"].push_back({{"type", 0},  // LINE_STRIP
                               {"pose", pose(origin, identity)},
                               {"thickness", 0.01},
                               {"scale_invariant", false},
                               {"points", points},
                               {"color", {{"r", 0.1}, {"g", 0.4}, {"b", 0.9}, {"a", 1.0}}},
                               {"colors", json::array()},
                               {"indices", json::array()}});
    entities.push_back(std::move(entity));
  }
  for (int b = 0; b < model.nbody; ++b) {
    const std::string frame = body_name(model, b);
    json entity = empty_entity(snapshot.sim_time, frame, "geometry/" + frame);
    bool any = false;
    for (int g = model.body_geomadr[b]; g >= 0 && g < model.body_geomadr[b] + model.body_geomnum[b];
         ++g) {
      if (model.geom_contype[g] == 0 && model.geom_conaffinity[g] == 0) continue;  // visual only
      add_geom(model, g, entity);
      any = true;
    }
    if (any) entities.push_back(std::move(entity));
  }
  return dump({{"deletions", json::array()}, {"entities", entities}});
}

std::string octomap_update_json(const octomap::OcTree* tree, double sim_time) {
  json entity = empty_entity(sim_time, "world", "octomap");
  entity["frame_locked"] = false;
  if (tree != nullptr) {
    const json grey = {{"r", 0.3}, {"g", 0.6}, {"b", 0.9}, {"a", 0.8}};
    const mjtNum identity[4] = {1, 0, 0, 0};
    for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it) {
      if (!tree->isNodeOccupied(*it)) continue;
      const double edge = it.getSize();
      const mjtNum centre[3] = {it.getX(), it.getY(), it.getZ()};
      entity["cubes"].push_back(
          {{"pose", pose(centre, identity)}, {"size", size(edge, edge, edge)}, {"color", grey}});
    }
  }
  return dump({{"deletions", json::array()}, {"entities", json::array({entity})}});
}

}  // namespace porthos::routes
