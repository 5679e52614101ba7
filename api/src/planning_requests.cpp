#include "porthos/api/planning_requests.hpp"

#include <cmath>

#include "porthos/api/error.hpp"

namespace porthos::api {

namespace {

Frame frame(ObjectReader& in, Frame fallback) {
  return in.optional_enum<Frame>("frame").value_or(fallback);
}

std::map<std::string, double> joint_map(const Json& value, const std::string& field) {
  if (!value.is_object())
    throw Error(ErrorCode::invalid_type, "field '" + field + "' must be an object");
  if (value.empty()) throw Error(ErrorCode::empty, field + " must name at least one joint");
  std::map<std::string, double> out;
  for (const auto& [name, v] : value.items()) out[name] = finite_number(v, field + "." + name);
  return out;
}

std::optional<std::uint64_t> seed(ObjectReader& in) {
  const auto value = in.optional_integer("seed");
  if (!value) return std::nullopt;
  if (*value < 0) throw Error(ErrorCode::out_of_range, "seed must be >= 0");
  return static_cast<std::uint64_t>(*value);
}

constexpr std::size_t kMaxCartesianWaypoints = 100;

CartesianSpec parse_cartesian(const Json& value) {
  ObjectReader in(value, "cartesian");
  CartesianSpec spec;
  const Json& waypoints = in.array("waypoints");
  if (waypoints.empty() || waypoints.size() > kMaxCartesianWaypoints) {
    throw Error(ErrorCode::invalid_value, "cartesian.waypoints takes 1 to " +
                                              std::to_string(kMaxCartesianWaypoints) + " poses");
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const std::string field = "cartesian.waypoints[" + std::to_string(i) + "]";
    if (!waypoints[i].is_object()) {
      throw Error(ErrorCode::invalid_type, "field '" + field + "' must be an object");
    }
    ObjectReader point(waypoints[i], field);
    CartesianWaypoint waypoint;
    waypoint.position = numbers<3>(point.array("position"), point.field("position"));
    if (const Json* q = point.optional_array("orientation")) {
      waypoint.orientation = unit_quaternion(*q, point.field("orientation"));
    }
    point.finish();
    spec.waypoints.push_back(waypoint);
  }
  if (const auto name = in.optional_string("frame")) {
    if (*name == "world") {
      spec.frame = CartesianFrame::world;
    } else if (*name == "base") {
      spec.frame = CartesianFrame::base;
    } else if (*name == "tool") {
      spec.frame = CartesianFrame::tool;
    } else {
      throw Error(ErrorCode::invalid_value,
                  "cartesian.frame must be 'world', 'base' or 'tool', got '" + *name + "'");
    }
  }
  spec.step = in.optional_number("step").value_or(spec.step);
  spec.max_joint_jump = in.optional_number("max_joint_jump").value_or(spec.max_joint_jump);
  spec.avoid_collisions = in.optional_boolean("avoid_collisions").value_or(spec.avoid_collisions);
  spec.min_fraction = in.optional_number("min_fraction").value_or(spec.min_fraction);
  in.finish();
  return spec;
}

}  // namespace

Pose2DSpec parse_pose2d(const Json& value, const std::string& field) {
  ObjectReader in(value, field);
  Pose2DSpec pose{in.number("x"), in.number("y"), in.angle("theta")};
  in.finish();
  for (const double coordinate : {pose.x, pose.y}) {
    if (std::abs(coordinate) > kMaxPlaneCoordinate) {
      throw Error(ErrorCode::out_of_range,
                  field + ": " + std::to_string(coordinate) + " m is " +
                      std::to_string(static_cast<int>(std::abs(coordinate) / 1000)) +
                      " km away; positions are in metres (at most " +
                      std::to_string(static_cast<int>(kMaxPlaneCoordinate)) + " m)");
    }
  }
  return pose;
}

PoseSpec parse_pose(const Json& value, const std::string& field) {
  ObjectReader in(value, field);
  PoseSpec pose;
  pose.position = numbers<3>(in.array("position"), in.field("position"));
  if (const Json* q = in.optional_array("orientation")) {
    pose.orientation = unit_quaternion(*q, in.field("orientation"));
  } else {
    pose.orientation_given = false;
  }
  pose.frame = frame(in, Frame::base);
  pose.position_tolerance =
      in.optional_number("position_tolerance").value_or(pose.position_tolerance);
  pose.orientation_tolerance =
      in.optional_number("orientation_tolerance").value_or(pose.orientation_tolerance);
  in.finish();
  require_positive(pose.position_tolerance, field + ".position_tolerance", 0.1, "m");
  require_positive(pose.orientation_tolerance, field + ".orientation_tolerance", 1.0, "rad");
  return pose;
}

CollisionSpec parse_collision(const Json& value, const std::string& field) {
  ObjectReader in(value, field);
  CollisionSpec spec;
  spec.sources = in.optional_enum<CollisionSources>("sources").value_or(spec.sources);
  spec.padding = in.optional_number("padding").value_or(spec.padding);
  in.finish();
  if (!(spec.padding >= 0.0 && spec.padding <= 0.1)) {
    throw Error(ErrorCode::out_of_range, field + ".padding must be in [0, 0.1] m");
  }
  return spec;
}

PlanRequest parse_plan(const Json& body) {
  ObjectReader in(body);
  PlanRequest r;
  r.group =
      in.optional_enum<MotionGroup>("group", ErrorCode::unknown_group).value_or(MotionGroup::arm);
  if (const Json* cartesian = in.optional_object("cartesian")) {
    if (in.optional_value("goal") != nullptr) {
      throw Error(ErrorCode::invalid_request,
                  "give either 'goal' or 'cartesian' (a straight-line arm motion), not both");
    }
    r.cartesian = parse_cartesian(*cartesian);
  } else {
    const Json& goal_json = in.object("goal");
    ObjectReader goal(goal_json, "goal");
    if (const Json* joints = goal.optional_value("joints"))
      r.joints = joint_map(*joints, "goal.joints");
    if (const Json* pose = goal.optional_object("pose")) r.pose = parse_pose(*pose, "goal.pose");
    if (const Json* pose2d = goal.optional_object("pose2d")) {
      r.pose2d = parse_pose2d(*pose2d, "goal.pose2d");
    }
    goal.finish();
    const int goals = r.joints.has_value() + r.pose.has_value() + r.pose2d.has_value();
    // A whole-body configuration: the base's pose2d with the arm's joints.
    const bool configuration =
        r.group == MotionGroup::whole_body && r.pose2d && r.joints && !r.pose;
    if (goals != 1 && !configuration) {
      throw Error(ErrorCode::invalid_request,
                  "goal needs exactly one of 'joints', 'pose' (arm) or 'pose2d' (base; whole_body "
                  "takes 'pose2d' with 'joints', or 'pose')");
    }
  }
  r.planner = in.optional_string("planner").value_or("");
  if (const Json* params = in.optional_object("params")) {
    for (const auto& [key, value] : params->items()) {
      if (value.is_string()) {
        r.params[key] = value.get<std::string>();
      } else if (value.is_number() || value.is_boolean()) {
        if (value.is_number()) finite_number(value, "params." + key);
        r.params[key] = value.is_boolean() ? (value.get<bool>() ? "1" : "0") : value.dump();
      } else {
        throw Error(ErrorCode::invalid_type,
                    "params." + key + " must be a string, number or boolean");
      }
    }
  }
  r.timeout = in.optional_number("timeout").value_or(r.timeout);
  r.seed = seed(in);
  r.wait = in.optional_boolean("wait").value_or(false);
  if (const Json* c = in.optional_object("collision"))
    r.collision = parse_collision(*c, "collision");
  if (const Json* c = in.optional_object("path_constraint")) {
    ObjectReader pc(*c, "path_constraint");
    OrientationConstraintSpec spec;
    spec.orientation = unit_quaternion(pc.array("orientation"), "path_constraint.orientation");
    spec.frame = frame(pc, Frame::base);
    if (const Json* tolerance = pc.optional_value("tolerance")) {
      if (tolerance->is_array()) {
        spec.tolerance = numbers<3>(*tolerance, "path_constraint.tolerance");
      } else {
        const double t = finite_number(*tolerance, "path_constraint.tolerance");
        spec.tolerance = {t, t, t};
      }
    }
    pc.finish();
    for (double t : spec.tolerance) require_positive(t, "path_constraint.tolerance", 3.15, "rad");
    r.path_constraint = spec;
  }
  r.velocity_scale = in.optional_number("velocity_scale").value_or(1.0);
  r.acceleration_scale = in.optional_number("acceleration_scale").value_or(1.0);
  r.simplify_timeout = in.optional_number("simplify_timeout").value_or(r.simplify_timeout);
  if (const Json* base = in.optional_object("base")) r.base_options = *base;
  in.finish();
  require_positive(r.timeout, "timeout", std::numeric_limits<double>::infinity(),
                   "s");  // the planners bound it
  require_positive(r.velocity_scale, "velocity_scale", 1.0);
  require_positive(r.acceleration_scale, "acceleration_scale", 1.0);
  if (!(r.simplify_timeout >= 0.0 && r.simplify_timeout <= 60.0)) {
    throw Error(ErrorCode::out_of_range, "simplify_timeout must be in [0, 60] s");
  }
  return r;
}

IkRequestSpec parse_ik(const Json& body) {
  ObjectReader in(body);
  IkRequestSpec r;
  r.group = in.optional_string("group").value_or("arm");
  r.pose = parse_pose(in.object("pose"), "pose");
  if (const Json* c = in.optional_object("collision"))
    r.collision = parse_collision(*c, "collision");
  r.check_collisions = in.optional_boolean("check_collisions").value_or(true);
  r.max_solutions = static_cast<int>(in.optional_integer("max_solutions").value_or(1));
  r.timeout = in.optional_number("timeout").value_or(r.timeout);
  r.seed = seed(in);
  in.finish();
  if (r.max_solutions < 1 || r.max_solutions > 32) {
    throw Error(ErrorCode::out_of_range, "max_solutions must be in [1, 32]");
  }
  require_positive(r.timeout, "timeout", 10.0, "s");
  return r;
}

CollisionCheckRequest parse_collision_check(const Json& body) {
  ObjectReader in(body);
  CollisionCheckRequest r;
  if (const Json* joints = in.optional_value("joints")) {
    if (!joints->is_object())
      throw Error(ErrorCode::invalid_type, "field 'joints' must be an object");
    for (const auto& [name, v] : joints->items())
      r.joints[name] = finite_number(v, "joints." + name);
  }
  if (const Json* c = in.optional_object("collision"))
    r.collision = parse_collision(*c, "collision");
  r.max_contacts = static_cast<int>(in.optional_integer("max_contacts").value_or(16));
  in.finish();
  if (r.max_contacts < 0 || r.max_contacts > 256) {
    throw Error(ErrorCode::out_of_range, "max_contacts must be in [0, 256]");
  }
  return r;
}

ExecuteRequest parse_execute(const Json& body) {
  ObjectReader in(body);
  ExecuteRequest r;
  r.plan = in.optional_string("plan");
  r.group = in.optional_enum<MotionGroup>("group", ErrorCode::unknown_group);
  if (const Json* t = in.optional_object("trajectory")) {
    ObjectReader traj(*t, "trajectory");
    TrajectorySpec spec;
    const Json& names = traj.array("joint_names");
    for (const auto& name : names) {
      if (!name.is_string()) throw Error(ErrorCode::invalid_type, "joint_names must be strings");
      spec.joint_names.push_back(name.get<std::string>());
    }
    const Json& points = traj.array("points");
    traj.finish();
    if (spec.joint_names.empty()) throw Error(ErrorCode::empty, "joint_names is empty");
    if (points.size() < 2) throw Error(ErrorCode::empty, "a trajectory needs at least 2 points");
    if (points.size() > 100000) throw Error(ErrorCode::out_of_range, "at most 100000 points");
    bool with_velocities = true;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string field = "trajectory.points[" + std::to_string(i) + "]";
      ObjectReader p(points[i], field);
      const double t = p.number("t");
      const Json& positions = p.array("positions");
      const Json* velocities = p.optional_array("velocities");
      p.finish();
      if (positions.size() != spec.joint_names.size()) {
        throw Error(ErrorCode::invalid_value, field + ".positions needs one value per joint");
      }
      if (i == 0 && t != 0.0)
        throw Error(ErrorCode::invalid_value, "the first point must have t = 0");
      if (i > 0 && !(t > spec.time.back())) {
        throw Error(ErrorCode::invalid_value, field + ".t must increase");
      }
      spec.time.push_back(t);
      std::vector<double> q;
      for (const auto& v : positions) q.push_back(finite_number(v, field + ".positions"));
      spec.positions.push_back(std::move(q));
      with_velocities = with_velocities && velocities != nullptr;
      if (velocities != nullptr) {
        if (velocities->size() != spec.joint_names.size()) {
          throw Error(ErrorCode::invalid_value, field + ".velocities needs one value per joint");
        }
        std::vector<double> qd;
        for (const auto& v : *velocities) qd.push_back(finite_number(v, field + ".velocities"));
        spec.velocities.push_back(std::move(qd));
      }
    }
    if (!with_velocities) spec.velocities.clear();
    if (spec.time.back() > 3600.0)
      throw Error(ErrorCode::out_of_range, "trajectories last at most 3600 s");
    r.trajectory = std::move(spec);
  }
  r.controller = in.optional_enum<BaseController>("controller", ErrorCode::unknown_controller);
  r.wait = in.optional_boolean("wait").value_or(false);
  if (const Json* base = in.optional_object("base")) r.base_options = *base;
  in.finish();
  if (r.plan.has_value() == r.trajectory.has_value()) {
    throw Error(ErrorCode::invalid_request,
                "give exactly one of 'plan' (a plan job id) and 'trajectory'");
  }
  return r;
}

}  // namespace porthos::api
