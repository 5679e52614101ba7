#include "tasks/task_runner.hpp"

#include <chrono>
#include <cmath>
#include <future>
#include <sstream>

#include <spdlog/spdlog.h>

#include "porthos/planning/ik.hpp"
#include "porthos/planning/kinematics.hpp"
#include "sim/command_checks.hpp"
#include "world/planning_scene_builder.hpp"

namespace porthos::tasks {

using planning::Isometry;

namespace {

// What one stage does.
struct Stage {
  enum class Kind { open, close, move, line };
  std::string name;
  Kind kind = Kind::move;
  std::vector<double> joints;    // move: the arm's goal (group order)
  planning::CartesianGoal line;  // line: its settings, and root-frame waypoints unless:
  // line: one waypoint this far from where the gripper is when the stage runs, in the root frame
  // (rise) or link7's (back off), so a shorter approach does not skew the lift that follows.
  std::optional<Eigen::Vector3d> rise;
  std::optional<Eigen::Vector3d> back_off;
  // line: when it cannot be planned, rise this far instead (unchecked: the open pads slide up
  // past the object they just let go of).
  std::optional<double> otherwise_rise;
  double padding = 0.01;  // m, known objects only (the OctoMap sees the object itself)
};

std::string metres(double value) {
  std::ostringstream out;
  out.precision(3);
  out << std::fixed << value << " m";
  return out.str();
}

Isometry translated(const Isometry& pose, const Eigen::Vector3d& by) {
  Isometry out = pose;
  out.translation() += by;
  return out;
}

// The gripper's geometry from the model: the tool centre point in link7, the jaw's opening.
planning::GripperGeometry gripper_geometry(const model::Scene& scene) {
  planning::GripperGeometry gripper;
  const mjModel& m = *scene.model;
  const int site = scene.robot.tcp_site();
  gripper.tcp =
      Eigen::Vector3d(m.site_pos[3 * site], m.site_pos[3 * site + 1], m.site_pos[3 * site + 2]);
  gripper.max_opening = scene.robot.max_gripper_opening();
  return gripper;
}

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

// Whether the straight line from configuration `from` to link7 at `to` (root frame) can be
// followed: the same Cartesian planning the stage will run, on the scene with the arm at `from`.
bool line_works(const planning::PlanningScenePtr& scene, const planning::JointVector& from,
                const Isometry& to, double padding, bool avoid_collisions, double min_fraction) {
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
    return planning::plan_arm(moved, request).success;
  } catch (const Error&) {
    return false;  // its start collides, say
  }
}

const planning::WorldObject* find_object(const planning::PlanningScene& scene,
                                         const std::string& name) {
  for (const auto& object : scene.objects) {
    if (object.name == name) return &object;
  }
  return nullptr;
}

bool is_free_body(const mjModel& m, const std::string& name) {
  const int body = mj_name2id(&m, mjOBJ_BODY, name.c_str());
  return body > 0 && m.body_jntnum[body] > 0 && m.jnt_type[m.body_jntadr[body]] == mjJNT_FREE;
}

// The box top the object's bottom would rest on at `position` (its centre), if any.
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

double yaw_of(const Eigen::Matrix3d& rotation) {
  return std::atan2(rotation(1, 0), rotation(0, 0));
}

}  // namespace

struct TaskPlan {
  std::string kind;  // "pick", "place"
  std::string object;
  double force = 3.0;
  double timeout = 60.0;
  std::vector<Stage> stages;
  std::optional<Eigen::Vector3d> place_at;  // world
};

namespace {

// The stages of a pick whose pre-grasp posture and grasp (link7, root frame) were checked.
std::shared_ptr<TaskPlan> pick_plan(const PickRequest& request, const TaskSettings& settings,
                                    std::vector<double> pre_grasp, const Isometry& grasp,
                                    double min_fraction) {
  auto plan = std::make_shared<TaskPlan>();
  plan->kind = "pick";
  plan->object = request.object;
  plan->force = request.force;
  plan->timeout = request.timeout;
  plan->stages.push_back({"open", Stage::Kind::open});
  Stage to_pre{"pre-grasp", Stage::Kind::move};
  to_pre.joints = std::move(pre_grasp);
  plan->stages.push_back(to_pre);
  Stage approach{"approach", Stage::Kind::line};
  approach.line.waypoints = {grasp};
  approach.line.min_fraction = min_fraction;
  approach.padding = settings.approach_padding;
  plan->stages.push_back(approach);
  plan->stages.push_back({"close", Stage::Kind::close});
  // Off its support: the object touches the table as the line starts, so it is not checked.
  Stage lift{"lift", Stage::Kind::line};
  lift.rise = Eigen::Vector3d(0, 0, settings.lift);
  lift.line.avoid_collisions = false;
  plan->stages.push_back(lift);
  return plan;
}

Error unknown_object(const planning::PlanningScene& scene, const std::string& name) {
  std::string names;
  for (const auto& object : scene.objects) names += (names.empty() ? "" : ", ") + object.name;
  return Error(ErrorCode::unknown_object, "no object '" + name + "' (objects: " + names + ")");
}

}  // namespace

TaskRunner::TaskRunner(sim::SimLoop& sim, motion::MotionService& motion, jobs::JobManager& jobs)
    : sim_(sim), motion_(motion), jobs_(jobs) {}

TaskRunner::~TaskRunner() { stop(); }

void TaskRunner::stop() {
  stopping_ = true;
  std::thread thread;
  {
    std::lock_guard lock(mutex_);
    if (running_) running_->request_cancel();
    thread = std::move(thread_);
  }
  if (thread.joinable()) thread.join();
}

jobs::JobPtr TaskRunner::pick(const PickRequest& request, nlohmann::json echo) {
  const auto state = sim_.latest();
  sim::check_command(*state->scene, sim::GripperCommand{0.0, request.force});  // the grip force
  const auto scene = motion_.planning_scene();
  const auto& robot = *scene->robot;
  if (!state->holding.empty()) {
    throw Error(ErrorCode::holding,
                "the gripper holds '" + state->holding + "' already; place it first");
  }
  const auto* object = find_object(*scene, request.object);
  if (object == nullptr) throw unknown_object(*scene, request.object);
  if (!is_free_body(*state->scene->model, request.object)) {
    throw Error(ErrorCode::not_graspable,
                "'" + request.object + "' is fixed in the scene; only free objects can be picked");
  }
  const auto gripper = gripper_geometry(*state->scene);
  const Eigen::Vector3d shoulder =
      scene->base_pose *
      planning::link_pose(robot, scene->current, robot.link_index("link1")).translation();
  const auto grasps = planning::primitive_grasps(*object, gripper, shoulder);
  if (grasps.grasps.empty()) throw Error(ErrorCode::not_graspable, grasps.why_none);

  // The most direct grasp whose pre-grasp and grasp have collision-free IK solutions.
  const auto open = with_open_fingers(robot, scene->current);
  int out_of_reach = 0;
  int in_collision = 0;
  for (const auto& grasp : grasps.grasps) {
    const Isometry at = scene->base_pose.inverse() * grasp.end_effector;
    const Eigen::Vector3d back = scene->base_pose.linear().transpose() * -grasp.approach;
    // The approach the lab wanted, or the least it accepted where that is out of reach.
    Isometry pre = translated(at, settings_.approach * back);
    auto pre_ik = solve(scene, pre, open, 0.01);
    if (!pre_ik.solution) {
      pre = translated(at, settings_.min_approach * back);
      pre_ik = solve(scene, pre, open, 0.01);
    }
    if (!pre_ik.solution) {
      ++(pre_ik.in_collision ? in_collision : out_of_reach);
      continue;
    }
    const auto at_ik =
        solve(scene, at, with_open_fingers(robot, *pre_ik.solution), settings_.approach_padding);
    if (!at_ik.solution) {
      ++(at_ik.in_collision ? in_collision : out_of_reach);
      continue;
    }
    const double approach_length = (pre.translation() - at.translation()).norm();
    const double min_fraction = std::min(1.0, settings_.min_approach / approach_length - 1e-6);
    if (!line_works(scene, with_open_fingers(robot, *pre_ik.solution), at,
                    settings_.approach_padding, true, min_fraction)) {
      ++out_of_reach;  // the straight approach leaves the joints' range, or touches something
      continue;
    }
    const auto plan =
        pick_plan(request, settings_, arm_values(robot, *pre_ik.solution), at, min_fraction);
    return start(plan, std::move(echo));
  }
  throw Error(ErrorCode::goal_unreachable,
              "no grasp of '" + request.object + "' can be reached from where the base stands (" +
                  std::to_string(grasps.grasps.size()) + " tried: " + std::to_string(out_of_reach) +
                  " out of reach, " + std::to_string(in_collision) +
                  " in collision); driving the base to it is not built yet");
}

jobs::JobPtr TaskRunner::place(const PlaceRequest& request, nlohmann::json echo) {
  const auto state = sim_.latest();
  const auto scene = motion_.planning_scene();
  const auto& robot = *scene->robot;
  if (state->holding != request.object) {
    throw Error(ErrorCode::not_attached,
                "the gripper does not hold '" + request.object + "'" +
                    (state->holding.empty() ? std::string(" (it holds nothing)")
                                            : " (it holds '" + state->holding + "')"));
  }
  const auto held = world::grasped_object(*state->scene, *state);
  if (!held || held->shapes.empty()) {
    throw Error(ErrorCode::not_graspable,
                "'" + request.object +
                    "' is not held by the fingers (a welded attachment is "
                    "detached with POST /v1/scene/detach)");
  }
  const auto& shape = held->shapes.front();
  const double half_height = shape.type == planning::Shape::Type::box ? shape.size.z()
                             : shape.type == planning::Shape::Type::capsule
                                 ? shape.size.y() + shape.size.x()
                             : shape.type == planning::Shape::Type::sphere ? shape.size.x()
                                                                           : shape.size.y();
  const Eigen::Vector3d target(request.position[0], request.position[1], request.position[2]);
  std::string near = "no table under it";
  if (!on_a_surface(*scene, request.object, target, half_height, near)) {
    throw Error(ErrorCode::invalid_goal, "no surface under (" + metres(target.x()) + ", " +
                                             metres(target.y()) + ", " + metres(target.z()) +
                                             "): the object's bottom would be at " +
                                             metres(target.z() - half_height) + " (" + near + ")");
  }
  // Upright at the target with the yaw it has in the hand now; link7 where that puts it.
  const Isometry link7_now = planning::link_pose(robot, scene->current, robot.link_index("link7"));
  const Isometry object_now = scene->base_pose * link7_now * held->link_to_object;
  Isometry object_at = Isometry::Identity();
  object_at.translation() = target + Eigen::Vector3d(0, 0, 0.002);
  object_at.linear() =
      Eigen::AngleAxisd(yaw_of(object_now.linear()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Isometry at = scene->base_pose.inverse() * object_at * held->link_to_object.inverse();
  const Isometry above = translated(at, Eigen::Vector3d(0, 0, settings_.lift));
  // A posture above the place from which lowering it in a straight line works.
  const auto above_ik = solve(scene, above, scene->current, 0.01, 4);
  std::optional<planning::JointVector> start_lowering;
  for (const auto& q : above_ik.solutions) {
    if (line_works(scene, q, at, 0.0, false, 1.0)) {
      start_lowering = q;
      break;
    }
  }
  if (!start_lowering) {
    throw Error(ErrorCode::goal_unreachable,
                "placing '" + request.object +
                    "' there is out of the arm's reach from where the "
                    "base stands" +
                    std::string(above_ik.in_collision ? " (or only in collision)" : "") +
                    "; driving the base there is not built yet");
  }
  auto plan = std::make_shared<TaskPlan>();
  plan->kind = "place";
  plan->object = request.object;
  plan->timeout = request.timeout;
  plan->place_at = target;
  Stage transport{"transport", Stage::Kind::move};
  transport.joints = arm_values(robot, *start_lowering);
  plan->stages.push_back(transport);
  Stage lower{"lower", Stage::Kind::line};
  lower.line.waypoints = {at};
  lower.line.avoid_collisions = false;  // it ends touching the table
  plan->stages.push_back(lower);
  plan->stages.push_back({"release", Stage::Kind::open});
  // Back along the fingers, or (where the wrist cannot) straight up out of the pads' reach.
  Stage retreat{"retreat", Stage::Kind::line};
  retreat.back_off = Eigen::Vector3d(0, -settings_.approach, 0);
  retreat.line.min_fraction = settings_.min_approach / settings_.approach;
  retreat.padding = 0.0;
  retreat.otherwise_rise = settings_.retreat_up;
  plan->stages.push_back(retreat);
  return start(plan, std::move(echo));
}

jobs::JobPtr TaskRunner::start(const std::shared_ptr<const TaskPlan>& plan, nlohmann::json echo) {
  std::lock_guard lock(mutex_);
  if (stopping_) throw Error(ErrorCode::unavailable, "the server is stopping");
  if (running_ && !jobs::finished(running_->state())) {
    throw Error(ErrorCode::conflict, "task '" + running_->id() + "' is running; cancel it first");
  }
  if (thread_.joinable()) thread_.join();  // the last task's thread has finished its job
  auto job = jobs_.add(jobs::JobKind::task, MotionGroup::arm, std::move(echo));
  job->start();
  running_ = job;
  thread_ = std::thread([this, job, plan] {
    try {
      run(job, *plan);
    } catch (const std::exception& error) {
      spdlog::error("task {}: {}", job->id(), error.what());
      job->fail(std::string("internal error: ") + error.what());
    }
  });
  return job;
}

namespace {

// One task's run, on the runner's thread: its stages in order, the report, the job's end.
class TaskRun {
 public:
  TaskRun(sim::SimLoop& sim, motion::MotionService& motion, const TaskSettings& settings,
          const std::atomic<bool>& stopping, jobs::JobPtr job, const TaskPlan& plan)
      : sim_(sim),
        motion_(motion),
        settings_(settings),
        stopping_(stopping),
        job_(std::move(job)),
        plan_(plan),
        started_(sim.latest()->sim_time) {}

  void run() {
    const double max_opening = sim_.latest()->scene->robot.max_gripper_opening();
    for (std::size_t i = 0; i < plan_.stages.size(); ++i) {
      const Stage& stage = plan_.stages[i];
      if (cancelled()) return finish(jobs::JobState::canceled, "canceled before " + stage.name);
      if (overdue()) return finish(jobs::JobState::failed, timed_out("before " + stage.name));
      job_->set_progress(jobs::TaskProgress{stage.name, i, plan_.stages.size(), 0.0});
      jobs::TaskStage done;
      done.name = stage.name;
      done.sim_time_start = sim_.latest()->sim_time;
      std::string error;
      jobs::JobState outcome = jobs::JobState::succeeded;
      if (stage.kind == Stage::Kind::open) {
        error = gripper(max_opening, [&](const sim::StateSnapshot& s) {
          return s.holding.empty() && s.gripper_opening > max_opening - 5e-4;
        });
      } else if (stage.kind == Stage::Kind::close) {
        error = gripper(0.0, [&](const sim::StateSnapshot& s) {
          return s.grasped && s.holding == plan_.object;
        });
      } else {
        outcome = motion_stage(stage, done, error);
      }
      if (!error.empty() && outcome == jobs::JobState::succeeded) outcome = jobs::JobState::failed;
      done.state = outcome;
      done.error = error;
      done.sim_time_end = sim_.latest()->sim_time;
      report_->stages.push_back(done);
      if (outcome != jobs::JobState::succeeded) {
        if (outcome == jobs::JobState::failed && overdue()) error = timed_out("in " + stage.name);
        return finish(outcome, error);
      }
    }
    finish(jobs::JobState::succeeded, "");
  }

 private:
  static constexpr std::chrono::milliseconds kPoll{5};

  bool cancelled() const { return job_->cancel_requested() || stopping_.load(); }
  // A reset takes the simulated time back: the task's waits would never end; it fails instead.
  bool overdue() const {
    const double now = sim_.latest()->sim_time;
    return now < started_ || now - started_ > plan_.timeout;
  }
  std::string timed_out(const std::string& where) const {
    return "the task ran past its timeout (" + std::to_string(plan_.timeout) +
           " s of simulated time) or the simulation was reset, " + where;
  }

  // Waits for a stage's job, passing a cancel on; its view once finished. While the server
  // stops (the simulation may be paused: a braking arm would never finish) it waits at most
  // TaskRunner::kStopWait, then leaves the job to the shutdown.
  jobs::JobView wait_for(const jobs::JobPtr& sub) const {
    bool forwarded = false;
    std::optional<std::chrono::steady_clock::time_point> stop_seen;
    while (!jobs::finished(sub->state())) {
      if (!forwarded && (cancelled() || overdue())) {
        sub->request_cancel();
        forwarded = true;
      }
      if (stopping_ && !stop_seen) stop_seen = std::chrono::steady_clock::now();
      if (stop_seen && std::chrono::steady_clock::now() - *stop_seen > TaskRunner::kStopWait) break;
      std::this_thread::sleep_for(kPoll);
    }
    return sub->view();
  }

  // The job MotionService makes of a request (or why it refused it).
  template <class Submit>
  static Result<jobs::JobPtr> accepted(const Submit& submit) {
    std::promise<Result<jobs::JobPtr>> promise;
    auto future = promise.get_future();
    submit([&promise](Result<jobs::JobPtr> result) { promise.set_value(std::move(result)); });
    return future.get();
  }

  Result<jobs::JobPtr> plan(const planning::ArmPlanRequest& request,
                            const nlohmann::json& echo) const {
    return accepted([&](const motion::MotionService::Accepted& reply) {
      motion_.plan_arm(motion_.planning_scene(), request, echo, reply);
    });
  }

  // A gripper command, then until `done` holds of the state; an error message, or empty.
  std::string gripper(double opening,
                      const std::function<bool(const sim::StateSnapshot&)>& done) const {
    const sim::GripperCommand command{opening, plan_.force};
    std::promise<Result<Done>> promise;
    auto future = promise.get_future();
    sim_.call(
        [command](sim::Simulation& simulation) {
          simulation.apply(command);
          return Done{};
        },
        [&promise](Result<Done> result) { promise.set_value(std::move(result)); });
    if (auto result = future.get(); !result.ok()) return result.error().what();
    const double from = sim_.latest()->sim_time;
    while (!done(*sim_.latest())) {
      if (stopping_) return "the server is stopping";
      const double now = sim_.latest()->sim_time;
      if (now < from) return "the simulation was reset";
      if (now - from > settings_.gripper_timeout) {
        return std::string("the fingers did not ") +
               (opening > 0 ? "open" : "close on '" + plan_.object + "'") + " within " +
               std::to_string(settings_.gripper_timeout) + " s";
      }
      std::this_thread::sleep_for(kPoll);
    }
    return {};
  }

  // The arm request of a move or line stage, its lines from where the gripper is now.
  planning::ArmPlanRequest request_of(const Stage& stage, const Isometry& gripper_now) const {
    planning::ArmPlanRequest request;
    if (stage.kind == Stage::Kind::move) {
      request.goal = planning::JointGoal{stage.joints};
      request.seed = 1;
    } else {
      planning::CartesianGoal line = stage.line;
      if (stage.rise) line.waypoints = {translated(gripper_now, *stage.rise)};
      if (stage.back_off) {
        line.waypoints = {gripper_now * translated(Isometry::Identity(), *stage.back_off)};
      }
      request.goal = line;
    }
    request.collision.octomap = false;
    request.collision.padding = stage.padding;
    return request;
  }

  // Plans a move or line stage (with its fallbacks) and executes it.
  jobs::JobState motion_stage(const Stage& stage, jobs::TaskStage& done, std::string& error) const {
    const auto now = motion_.planning_scene();
    const Isometry gripper_now =
        planning::link_pose(*now->robot, now->current, now->robot->end_effector());
    auto request = request_of(stage, gripper_now);
    const nlohmann::json echo = {{"task", job_->id()}, {"stage", stage.name}};
    auto planned = plan(request, echo);
    // A start a little inside the padding (left there by the last stage, or by hand): plan with
    // less, down to 2 mm, rather than refuse.
    for (const double padding : {0.005, 0.002}) {
      if (stage.kind != Stage::Kind::move || request.collision.padding <= padding) break;
      if (planned.ok() || planned.error().code() != ErrorCode::start_in_collision) break;
      request.collision.padding = padding;
      done.figures["padding"] = padding;
      planned = plan(request, echo);
    }
    const bool first_failed =
        !planned.ok() || wait_for(planned.value()).state != jobs::JobState::succeeded;
    if (stage.otherwise_rise && first_failed && !cancelled()) {
      planning::CartesianGoal up;
      up.waypoints = {translated(gripper_now, Eigen::Vector3d(0, 0, *stage.otherwise_rise))};
      up.min_fraction = 0.5;
      up.avoid_collisions = false;
      request.goal = up;
      planned = plan(request, echo);
      done.figures["rose_instead"] = 1.0;
    }
    if (!planned.ok()) {
      error = stage.name + ": " + planned.error().what();
      return jobs::JobState::failed;
    }
    const auto plan_view = wait_for(planned.value());
    const auto* result =
        std::get_if<std::shared_ptr<const planning::ArmPlanResult>>(&plan_view.result);
    done.planning_time = result != nullptr && *result ? (*result)->planning_time : 0.0;
    if (plan_view.state != jobs::JobState::succeeded || result == nullptr || !*result) {
      error = stage.name + ": " + plan_view.error;
      return plan_view.state == jobs::JobState::canceled ? jobs::JobState::canceled
                                                         : jobs::JobState::failed;
    }
    done.figures["path_length"] = (*result)->ee_path_length;
    if ((*result)->planner == "cartesian") done.figures["fraction"] = (*result)->fraction;
    auto executed = accepted([&](const motion::MotionService::Accepted& reply) {
      motion_.execute_arm({(*result)->trajectory, (*result)->joint_names, *result}, echo, reply);
    });
    if (!executed.ok()) {
      error = stage.name + ": " + executed.error().what();
      return jobs::JobState::failed;
    }
    const auto run_view = wait_for(executed.value());
    if (const auto* outcome = std::get_if<execution::ArmExecutionOutcome>(&run_view.result)) {
      done.execution_time = outcome->duration;
      done.figures["max_tracking_error"] = outcome->max_tracking_error;
    }
    if (run_view.state == jobs::JobState::succeeded) return jobs::JobState::succeeded;
    error = stage.name + ": " + run_view.error;
    return run_view.state == jobs::JobState::canceled ? jobs::JobState::canceled
                                                      : jobs::JobState::failed;
  }

  void finish(jobs::JobState state, const std::string& error) {
    const auto last = sim_.latest();
    report_->holding = last->holding.empty() ? std::nullopt : std::optional(last->holding);
    report_->figures["sim_time"] = last->sim_time - started_;
    if (plan_.place_at) {
      for (const auto& body : last->world_bodies) {
        const char* name = mj_id2name(last->scene->model.get(), mjOBJ_BODY, body.body);
        if (name == nullptr || plan_.object != name) continue;
        const Eigen::Vector3d at(body.position[0], body.position[1], body.position[2]);
        report_->figures["placement_error_xy"] = (at - *plan_.place_at).head<2>().norm();
        report_->figures["placement_error_z"] = at.z() - plan_.place_at->z();
        const auto& q = body.quaternion;  // w x y z
        report_->figures["tilt"] =
            std::acos(std::clamp(1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]), -1.0, 1.0));
      }
    }
    if (state == jobs::JobState::succeeded) {
      job_->succeed(report_);
    } else if (state == jobs::JobState::canceled) {
      job_->cancelled(error, report_);
    } else {
      job_->fail(error, report_);
    }
  }

  sim::SimLoop& sim_;
  motion::MotionService& motion_;
  const TaskSettings& settings_;
  const std::atomic<bool>& stopping_;
  const jobs::JobPtr job_;
  const TaskPlan& plan_;
  const double started_;  // s of simulated time
  std::shared_ptr<jobs::TaskReport> report_ = std::make_shared<jobs::TaskReport>();
};

}  // namespace

void TaskRunner::run(const jobs::JobPtr& job, const TaskPlan& plan) {
  TaskRun(sim_, motion_, settings_, stopping_, job, plan).run();
}

}  // namespace porthos::tasks
