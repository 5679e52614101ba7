#include "tasks/task_stages.hpp"

#include <cmath>
#include <sstream>

#include "porthos/common/error.hpp"
#include "porthos/planning/collision_checker.hpp"
#include "porthos/planning/ik.hpp"
#include "porthos/planning/kinematics.hpp"

namespace porthos::tasks {

using planning::Isometry;

Isometry translated(const Isometry& pose, const Eigen::Vector3d& by) {
  Isometry out = pose;
  out.translation() += by;
  return out;
}

namespace {

// m: the arm's links keep this from the known objects all along the lowering line (the object
// it holds ends 2 mm above its support). The stage plans the line again from where the transport
// stopped, a few millimetres off, and the arm is redundant: an elbow that would end a hair above
// a table's edge there leaves the swept check nothing to prove the motion with (it proves ends
// that keep at least swept_spacing / 32 more than the padding), and a real arm would scrape it.
constexpr double kLoweringArmClearance = 0.01;
// m: the hand (link7, the fingers) ends where the object's place puts it, from any start; it
// may hold a short object near its support, but not closer than this.
constexpr double kLoweringHandClearance = 0.001;

// The arm's values of a full joint vector, and a full vector with the fingers open.
std::vector<double> arm_values(const planning::RobotModel& robot, const planning::JointVector& q) {
  std::vector<double> out;
  for (int v : robot.group("arm")) out.push_back(q[v]);
  return out;
}
planning::JointVector with_open_fingers(const planning::RobotModel& robot,
                                        planning::JointVector q) {
  for (int v : robot.group("gripper")) {
    const auto& limits = robot.variables()[v].limits;
    q[v] = std::abs(limits.upper) > std::abs(limits.lower) ? limits.upper : limits.lower;
  }
  return q;
}

// `q` with the arm at `arm` (group order).
planning::JointVector with_arm(const planning::RobotModel& robot, planning::JointVector q,
                               const std::vector<double>& arm) {
  const auto& group = robot.group("arm");
  for (std::size_t i = 0; i < group.size() && i < arm.size(); ++i) q[group[i]] = arm[i];
  return q;
}

// `q` with the arm at `hint`, when there is one.
planning::JointVector hinted(const planning::RobotModel& robot, planning::JointVector q,
                             const IkHint& hint) {
  if (!hint) return q;
  return with_arm(robot, std::move(q), *hint);
}

struct IkOutcome {
  std::optional<planning::JointVector> solution;  // the first of `solutions`
  std::vector<planning::JointVector> solutions;
  bool in_collision = false;
};

// IK of a link7 pose (root frame) whose solutions `collision` (known objects) accepts.
IkOutcome solve(const planning::PlanningScenePtr& scene, const Isometry& link7,
                const planning::JointVector& seed, std::optional<double> padding,
                int max_solutions = 1) {
  const auto& robot = *scene->robot;
  planning::IkRequest ik;
  ik.target = link7;
  ik.max_attempts = 60;
  ik.max_solutions = max_solutions;
  std::optional<planning::CollisionChecker> checker;
  if (padding) {
    planning::CollisionOptions options;
    options.octomap = false;
    options.padding = *padding;
    options.moving_variables = robot.group("arm");
    checker.emplace(scene, options);
    ik.accept = [&](const planning::JointVector& q) { return checker->valid(q); };
  }
  // IK restarts near its seed: from an arm folded far from the target it may find nothing, so
  // the home posture (arm up, the fingers as in `seed`) is a second seed.
  planning::JointVector home = robot.default_positions();
  for (int v : robot.group("gripper")) home[v] = seed[v];
  IkOutcome out;
  for (const auto& from : {seed, home}) {
    const auto result = planning::solve_ik(robot, robot.group("arm"), from, ik);
    out.in_collision = out.in_collision || result.rejected > 0;
    if (!result.solutions.empty()) {
      out.solution = result.solutions.front();
      out.solutions = result.solutions;
      break;
    }
  }
  return out;
}

// The path (arm values) of the straight line from configuration `from` to link7 at `to` (root
// frame) where it can be followed: the same Cartesian planning the stage will run, on the scene
// with the arm at `from`.
std::optional<std::vector<std::vector<double>>> line_path(const planning::PlanningScenePtr& scene,
                                                          const planning::JointVector& from,
                                                          const Isometry& to, double padding,
                                                          bool avoid_collisions,
                                                          double min_fraction) {
  auto moved = std::make_shared<planning::PlanningScene>(*scene);
  moved->current = from;
  planning::ArmPlanRequest request;
  planning::CartesianGoal line;
  line.waypoints = {to};
  line.avoid_collisions = avoid_collisions;
  line.min_fraction = min_fraction;
  request.goal = line;
  request.collision.octomap = false;
  request.collision.padding = padding;
  try {
    auto result = planning::plan_arm(moved, request);
    if (!result.success) return std::nullopt;
    return std::move(result.path);
  } catch (const Error&) {
    return std::nullopt;  // its start collides, say
  }
}

bool line_works(const planning::PlanningScenePtr& scene, const planning::JointVector& from,
                const Isometry& to, double padding, bool avoid_collisions, double min_fraction) {
  return line_path(scene, from, to, padding, avoid_collisions, min_fraction).has_value();
}

// The robot without the shapes of `links`.
std::shared_ptr<const planning::RobotModel> without_shapes(const planning::RobotModel& robot,
                                                           const std::vector<int>& links) {
  auto kept = robot.links();
  for (int l : links) kept[l].shapes.clear();
  return std::make_shared<planning::RobotModel>(robot.name(), std::move(kept), robot.variables(),
                                                robot.groups(),
                                                robot.links()[robot.end_effector()].name);
}

// Whether, at every configuration of `path` (arm values, written into `from`), the hand holding
// `held` (its touch links: link7, the claws) keeps kLoweringHandClearance from the known objects
// and the rest of the arm kLoweringArmClearance. What it holds is not checked here.
bool lowering_keeps_clear(const planning::PlanningScenePtr& scene,
                          const planning::JointVector& from,
                          const std::vector<std::vector<double>>& path,
                          const planning::AttachedObject& held) {
  auto bare = std::make_shared<planning::PlanningScene>(*scene);
  bare->attached.clear();
  auto arm_alone = std::make_shared<planning::PlanningScene>(*bare);
  arm_alone->robot = without_shapes(*scene->robot, held.touch_links);
  planning::CollisionOptions options;
  options.octomap = false;
  options.self = false;
  options.moving_variables = scene->robot->group("arm");
  options.padding = kLoweringHandClearance;
  planning::CollisionChecker hand(bare, options);
  options.padding = kLoweringArmClearance;
  planning::CollisionChecker arm(arm_alone, options);
  for (const auto& values : path) {
    const auto q = with_arm(*scene->robot, from, values);
    if (!hand.valid(q) || !arm.valid(q)) return false;
  }
  return true;
}

double yaw_of(const Eigen::Matrix3d& rotation) {
  return std::atan2(rotation(1, 0), rotation(0, 0));
}

// The stages of a pick whose pre-grasp posture and grasp (link7, root frame) were checked.
std::vector<Stage> pick_sequence(const TaskSettings& settings, std::vector<double> pre_grasp,
                                 const Isometry& grasp, double min_fraction) {
  std::vector<Stage> stages;
  stages.push_back({"open", Stage::Kind::open});
  Stage to_pre{"pre-grasp", Stage::Kind::move};
  to_pre.joints = std::move(pre_grasp);
  stages.push_back(to_pre);
  Stage approach{"approach", Stage::Kind::line};
  approach.line.waypoints = {grasp};
  approach.line.min_fraction = min_fraction;
  approach.padding = settings.approach_padding;
  stages.push_back(approach);
  stages.push_back({"close", Stage::Kind::close});
  // Off its support: the object touches the table as the line starts, so it is not checked.
  Stage lift{"lift", Stage::Kind::line};
  lift.rise = Eigen::Vector3d(0, 0, settings.lift);
  lift.line.avoid_collisions = false;
  stages.push_back(lift);
  return stages;
}

// The stages of a place whose posture above the place and lowering line were checked.
std::vector<Stage> place_sequence(const TaskSettings& settings, std::vector<double> above,
                                  const Isometry& at) {
  std::vector<Stage> stages;
  Stage transport{"transport", Stage::Kind::move};
  transport.joints = std::move(above);
  stages.push_back(transport);
  Stage lower{"lower", Stage::Kind::line};
  lower.line.waypoints = {at};
  // Checked unpadded: the object ends 2 mm above the table, and the arm reaching over a table's
  // edge must not be lowered onto it.
  lower.padding = 0.0;
  stages.push_back(lower);
  stages.push_back({"release", Stage::Kind::open});
  // Back along the fingers, or (where the wrist cannot) straight up out of the pads' reach.
  Stage retreat{"retreat", Stage::Kind::line};
  retreat.back_off = Eigen::Vector3d(0, -settings.approach, 0);
  retreat.line.min_fraction = settings.min_approach / settings.approach;
  retreat.padding = 0.0;
  retreat.otherwise_rise = settings.retreat_up;
  stages.push_back(retreat);
  return stages;
}

}  // namespace

std::string StageSearch::summary() const {
  return std::to_string(tried) + " tried: " + std::to_string(out_of_reach) + " out of reach, " +
         std::to_string(in_collision) + " in collision";
}

std::string metres(double value) {
  std::ostringstream out;
  out.precision(3);
  out << std::fixed << value << " m";
  return out.str();
}

planning::GripperGeometry gripper_geometry(const model::Scene& scene) {
  planning::GripperGeometry gripper;
  const mjModel& m = *scene.model;
  const int site = scene.robot.tcp_site();
  gripper.tcp =
      Eigen::Vector3d(m.site_pos[3 * site], m.site_pos[3 * site + 1], m.site_pos[3 * site + 2]);
  gripper.max_opening = scene.robot.max_gripper_opening();
  return gripper;
}

planning::Grasp grasp_at(const Isometry& tcp, const planning::GripperGeometry& gripper) {
  planning::Grasp grasp;
  grasp.kind = "given";
  grasp.end_effector = tcp * translated(Isometry::Identity(), -gripper.tcp);
  grasp.approach = tcp.linear().col(1);
  return grasp;
}

planning::PlanningScenePtr with_arm_at(const planning::PlanningScene& scene,
                                       const std::vector<double>& arm) {
  auto moved = std::make_shared<planning::PlanningScene>(scene);
  moved->current = with_arm(*scene.robot, std::move(moved->current), arm);
  return moved;
}

std::optional<std::vector<Stage>> pick_stages(const planning::PlanningScenePtr& scene,
                                              const planning::WorldObject& object,
                                              const planning::GripperGeometry& gripper,
                                              const std::optional<planning::Grasp>& given,
                                              const TaskSettings& settings, StageSearch& search,
                                              const IkHint& hint) {
  const auto& robot = *scene->robot;
  const Eigen::Vector3d shoulder =
      scene->base_pose *
      planning::link_pose(robot, scene->current, robot.link_index("link1")).translation();
  const auto grasps = given ? std::vector<planning::Grasp>{*given}
                            : planning::primitive_grasps(object, gripper, shoulder).grasps;
  const auto open = with_open_fingers(robot, hinted(robot, scene->current, hint));
  for (const auto& grasp : grasps) {
    ++search.tried;
    const Isometry at = scene->base_pose.inverse() * grasp.end_effector;
    const Eigen::Vector3d back = scene->base_pose.linear().transpose() * -grasp.approach;
    // The approach the lab wanted, or the least it accepted where that is out of reach.
    Isometry pre = translated(at, settings.approach * back);
    auto pre_ik = solve(scene, pre, open, 0.01);
    if (!pre_ik.solution) {
      pre = translated(at, settings.min_approach * back);
      pre_ik = solve(scene, pre, open, 0.01);
    }
    if (!pre_ik.solution) {
      ++(pre_ik.in_collision ? search.in_collision : search.out_of_reach);
      continue;
    }
    const auto at_ik =
        solve(scene, at, with_open_fingers(robot, *pre_ik.solution), settings.approach_padding);
    if (!at_ik.solution) {
      ++(at_ik.in_collision ? search.in_collision : search.out_of_reach);
      continue;
    }
    const double approach_length = (pre.translation() - at.translation()).norm();
    const double min_fraction = std::min(1.0, settings.min_approach / approach_length - 1e-6);
    if (!line_works(scene, with_open_fingers(robot, *pre_ik.solution), at,
                    settings.approach_padding, true, min_fraction)) {
      ++search
            .out_of_reach;  // the straight approach leaves the joints' range, or touches something
      continue;
    }
    return pick_sequence(settings, arm_values(robot, *pre_ik.solution), at, min_fraction);
  }
  return std::nullopt;
}

std::optional<std::vector<Stage>> place_stages(const planning::PlanningScenePtr& scene,
                                               const planning::AttachedObject& held,
                                               const Eigen::Vector3d& target,
                                               const TaskSettings& settings, StageSearch& search,
                                               const IkHint& hint) {
  const auto& robot = *scene->robot;
  // Upright at the target with the yaw it has in the hand now; link7 where that puts it.
  const Isometry link7_now = planning::link_pose(robot, scene->current, robot.link_index("link7"));
  const Isometry object_now = scene->base_pose * link7_now * held.link_to_object;
  Isometry object_at = Isometry::Identity();
  object_at.translation() = target + Eigen::Vector3d(0, 0, 0.002);
  object_at.linear() =
      Eigen::AngleAxisd(yaw_of(object_now.linear()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Isometry at = scene->base_pose.inverse() * object_at * held.link_to_object.inverse();
  const Isometry above = translated(at, Eigen::Vector3d(0, 0, settings.lift));
  // A posture above the place from which lowering it in a straight line works, the arm clear
  // of the tables.
  const auto above_ik = solve(scene, above, hinted(robot, scene->current, hint), 0.01, 4);
  ++search.tried;
  for (const auto& q : above_ik.solutions) {
    const auto lowering = line_path(scene, q, at, 0.0, true, 1.0);
    if (lowering && lowering_keeps_clear(scene, q, *lowering, held)) {
      return place_sequence(settings, arm_values(robot, q), at);
    }
  }
  ++(above_ik.in_collision ? search.in_collision : search.out_of_reach);
  return std::nullopt;
}

std::optional<std::vector<double>> carry_posture(const planning::PlanningScenePtr& scene,
                                                 const planning::AttachedObject* held) {
  const auto& robot = *scene->robot;
  if (held == nullptr) {
    planning::JointVector home = robot.default_positions();
    return arm_values(robot, home);
  }
  // The object as it is held (root frame), moved in over the front of the base 5 cm above its
  // height (clear of the table it was lifted from, with the base's 5 cm placement margin), or
  // 10 or 0, and turned about the vertical (it stays upright), the fingers pointing ahead first:
  // the first of these with a collision-free IK solution.
  const Isometry link7_now = planning::link_pose(robot, scene->current, robot.link_index("link7"));
  const Isometry object_now = link7_now * held->link_to_object;
  const Eigen::Vector3d shoulder =
      planning::link_pose(robot, scene->current, robot.link_index("link1")).translation();
  // The fingers' horizontal direction; held from above they point down: then the closing axis's.
  Eigen::Vector3d fingers = link7_now.linear().col(1);
  if (std::abs(fingers.z()) > 0.9) fingers = link7_now.linear().col(0);
  const double ahead_first = -std::atan2(fingers.y(), fingers.x());
  for (const double rise : {0.05, 0.10, 0.0}) {  // clear of a table top first
    for (const double ahead : {0.22, 0.28, 0.34}) {
      for (const double turn : {0.0, -0.4, 0.4, -0.8, 0.8, -1.2, 1.2}) {
        Isometry object_at = object_now;
        object_at.translation() = Eigen::Vector3d(shoulder.x() + ahead, shoulder.y(),
                                                  object_now.translation().z() + rise);
        object_at.linear() =
            Eigen::AngleAxisd(ahead_first + turn, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
            object_now.linear();
        const auto ik =
            solve(scene, object_at * held->link_to_object.inverse(), scene->current, 0.01);
        if (ik.solution) return arm_values(robot, *ik.solution);
      }
    }
  }
  return std::nullopt;
}

bool on_a_surface(const planning::PlanningScene& scene, const std::string& held,
                  const Eigen::Vector3d& position, double half_height, std::string& near) {
  for (const auto& object : scene.objects) {
    if (object.name == held) continue;
    for (const auto& shape : object.shapes) {
      if (shape.type != planning::Shape::Type::box) continue;
      const Isometry pose = object.pose * shape.origin;
      const Eigen::Vector3d local = pose.inverse() * position;
      const double top = pose.translation().z() + shape.size.z();
      const bool over =
          std::abs(local.x()) <= shape.size.x() && std::abs(local.y()) <= shape.size.y();
      if (!over) continue;
      near = object.name + "'s top at " + metres(top);
      if (std::abs(position.z() - half_height - top) <= 0.01) return true;
    }
  }
  return false;
}

}  // namespace porthos::tasks
