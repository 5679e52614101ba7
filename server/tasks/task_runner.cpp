#include "tasks/task_runner.hpp"

#include <chrono>

#include <boost/asio/post.hpp>
#include <limits>

#include <spdlog/spdlog.h>

#include "porthos/planning/base_collision.hpp"
#include "porthos/planning/base_placement.hpp"
#include "porthos/planning/base_planner.hpp"
#include "porthos/planning/kinematics.hpp"
#include "porthos/planning/shape_distance.hpp"
#include "sim/command_checks.hpp"
#include "tasks/task_run.hpp"
#include "tasks/task_stages.hpp"
#include "world/planning_scene_builder.hpp"

namespace porthos::tasks {

namespace {

// How often a task places the base again when the arm's stages fail where it stopped.
constexpr int kMaxReplacements = 1;
// How far (m) a given grasp's tool centre point may be outside the object.
constexpr double kGraspSlack = 0.005;

Error server_stopping() { return Error(ErrorCode::unavailable, "the server is stopping"); }

bool is_free_body(const mjModel& m, const std::string& name) {
  const int body = mj_name2id(&m, mjOBJ_BODY, name.c_str());
  return body > 0 && m.body_jntnum[body] > 0 && m.jnt_type[m.body_jntadr[body]] == mjJNT_FREE;
}

Error unknown_object(const planning::PlanningScene& scene, const std::string& name) {
  std::string names;
  for (const auto& object : scene.objects) names += (names.empty() ? "" : ", ") + object.name;
  return Error(ErrorCode::unknown_object, "no object '" + name + "' (objects: " + names + ")");
}

double half_height_of(const planning::Shape& shape) {
  switch (shape.type) {
    case planning::Shape::Type::box:
      return shape.size.z();
    case planning::Shape::Type::capsule:
      return shape.size.y() + shape.size.x();
    case planning::Shape::Type::sphere:
      return shape.size.x();
    default:
      return shape.size.y();  // cylinder: radius, half length
  }
}

std::string pose_text(const planning::Pose2D& pose) {
  return "(" + metres(pose.x) + ", " + metres(pose.y) + ", " + std::to_string(pose.theta) + " rad)";
}

// The arm's stages of a task from where the base stands in a scene (pick_stages or place_stages
// with what they need bound), or nullopt; `hint` seeds its IK, `found` gets where it found them.
using ArmStages = std::function<std::optional<std::vector<Stage>>(
    const planning::PlanningScenePtr& scene, const IkHint& hint, IkHint& found)>;

// Base placement, carry and drive stages towards a pose from which `arm` finds its stages (and
// where, in `found`), or throws goal_unreachable: `why_not_here` and how the search went.
std::vector<Stage> drive_stages(const std::string& task, const planning::PlanningScenePtr& scene,
                                const model::DriveLimits& limits,
                                const planning::AttachedObject* held, const Eigen::Vector2d& target,
                                const ArmStages& arm, IkHint& found,
                                const std::string& why_not_here) {
  const auto carry = carry_posture(scene, held);
  if (!carry) {
    throw Error(ErrorCode::goal_unreachable,
                why_not_here + ", and the arm has no collision-free posture to drive with");
  }
  const auto carrying = with_arm_at(*scene, *carry);
  const auto started = std::chrono::steady_clock::now();
  planning::BasePlacement searched;
  const auto works = [&](const planning::PlanningScenePtr& there) {
    return arm(there, std::nullopt, found).has_value();
  };
  const auto placement = planning::place_base(carrying, target, works, {}, &searched);
  const std::chrono::duration<double> seconds = std::chrono::steady_clock::now() - started;
  if (!placement) {
    const std::string candidates = std::to_string(searched.candidates);
    throw Error(
        ErrorCode::goal_unreachable,
        why_not_here +
            (searched.tried == 0
                 ? ", and no base pose around it is collision-free (" + candidates + " tried)"
                 : ", and from none of the " + std::to_string(searched.tried) +
                       " nearest collision-free base poses around it either (of " + candidates +
                       ")"));
  }
  // The drive itself, planned once here so a base that cannot get there is refused before
  // anything moves (the stage plans it again from where the base is then).
  std::string no_drive;
  try {
    const auto drive = planning::plan_base(carrying, task_drive_request(placement->pose, limits));
    if (!drive.success) no_drive = drive.error;
  } catch (const Error& refused) {
    no_drive = refused.what();
  }
  if (!no_drive.empty()) {
    throw Error(ErrorCode::goal_unreachable, why_not_here + ", and the base cannot drive to " +
                                                 pose_text(placement->pose) + ": " + no_drive);
  }
  Stage note{"base placement", Stage::Kind::note};
  note.figures = {{"x", placement->pose.x},         {"y", placement->pose.y},
                  {"theta", placement->pose.theta}, {"travel", placement->travel},
                  {"turn", placement->turn},        {"poses_tried", placement->tried},
                  {"search_time", seconds.count()}};
  Stage carry_stage{"carry", Stage::Kind::move};
  carry_stage.joints = *carry;
  Stage drive{"drive", Stage::Kind::drive};
  drive.drive_to = placement->pose;
  spdlog::info("{}: driving to {} first ({} poses tried in {:.2f} s)", task,
               pose_text(placement->pose), placement->tried, seconds.count());
  return {note, carry_stage, drive};
}

const planning::AttachedObject* attached(const planning::PlanningScene& scene,
                                         const std::string& name) {
  for (const auto& object : scene.attached) {
    if (object.name == name) return &object;
  }
  return nullptr;
}

// Starts `plan` with the drive towards where `arm` works, and has it check `arm` again where the
// base stopped: a centimetre off the placement may be just out of reach, so once it places and
// drives again from there before it gives up.
void drive_first(TaskPlan& plan, const planning::PlanningScenePtr& scene,
                 const model::DriveLimits& limits, const std::string& held,
                 const Eigen::Vector2d& target, const ArmStages& arm,
                 const std::function<planning::PlanningScenePtr()>& scene_now,
                 const std::string& why_not_here) {
  auto hint = std::make_shared<IkHint>();
  const std::string task = plan.kind + " '" + plan.object + "'";
  plan.stages =
      drive_stages(task, scene, limits, attached(*scene, held), target, arm, *hint, why_not_here);
  plan.stage_count += plan.stages.size();
  auto again = std::make_shared<int>(kMaxReplacements);
  plan.after_drive = [hint, again, task, kind = plan.kind, arm, scene_now, limits, held,
                      target](const std::function<bool()>& cancelled) {
    // The task's own cancel, not only the server's stop, ends the search between poses.
    const ArmStages checked_arm = [&](const planning::PlanningScenePtr& there, const IkHint& hint,
                                      IkHint& found) {
      if (cancelled()) throw TaskCanceled();
      return arm(there, hint, found);
    };
    const auto there = scene_now();
    IkHint found;
    if (auto stages = checked_arm(there, *hint, found)) return std::move(*stages);
    const std::string why = "from where the base stopped (" +
                            pose_text(planning::base_pose_2d(*there)) + "), the " + kind +
                            " is out of the arm's reach";
    if ((*again)-- <= 0) throw Error(ErrorCode::goal_unreachable, why);
    spdlog::info("{}: {}; placing the base again", task, why);
    return drive_stages(task, there, limits, attached(*there, held), target, checked_arm, *hint,
                        why);
  };
}

}  // namespace

TaskRunner::TaskRunner(sim::SimLoop& sim, motion::MotionService& motion, jobs::JobManager& jobs)
    : sim_(sim), motion_(motion), jobs_(jobs) {}

TaskRunner::~TaskRunner() { stop(); }

void TaskRunner::stop() {
  stopping_ = true;
  checks_.join();  // a check under way finishes; queued ones refuse (the server is stopping)
  std::thread thread;
  {
    std::lock_guard lock(mutex_);
    if (running_) running_->request_cancel();
    thread = std::move(thread_);
  }
  if (thread.joinable()) thread.join();
}

void TaskRunner::refuse_if_stopping() const {
  if (stopping_) throw server_stopping();
}

void TaskRunner::submit(std::function<jobs::JobPtr()> check_and_start, Done done) {
  if (stopping_) return done(server_stopping());
  if (pending_checks_.fetch_add(1) >= kMaxPendingChecks) {
    pending_checks_.fetch_sub(1);
    return done(Error(ErrorCode::queue_full, "too many tasks are waiting to be checked"));
  }
  boost::asio::post(checks_, [this, work = std::move(check_and_start), done = std::move(done)] {
    try {
      done(work());
    } catch (const Error& error) {
      done(error);
    } catch (const std::exception& error) {
      done(Error(ErrorCode::internal, error.what()));
    } catch (...) {
      done(Error(ErrorCode::internal, "the task check failed"));
    }
    pending_checks_.fetch_sub(1);
  });
}

void TaskRunner::check_idle() {
  std::lock_guard lock(mutex_);
  refuse_unless_idle();
}

void TaskRunner::refuse_unless_idle() const {
  if (stopping_) throw server_stopping();
  if (running_ && !jobs::finished(running_->state())) {
    throw Error(ErrorCode::conflict, "task '" + running_->id() + "' is running; cancel it first");
  }
}

jobs::JobPtr TaskRunner::pick(const PickRequest& request, nlohmann::json echo) {
  check_idle();  // before the checks, which may search base poses for seconds
  const auto state = sim_.latest();
  sim::check_command(*state->scene, sim::GripperCommand{0.0, request.force});  // the grip force
  const auto scene = motion_.planning_scene();
  if (!state->holding.empty()) {
    throw Error(ErrorCode::holding,
                "the gripper holds '" + state->holding + "' already; place it first");
  }
  const auto* object = scene->find_object(request.object);
  if (object == nullptr) throw unknown_object(*scene, request.object);
  if (!is_free_body(*state->scene->model, request.object)) {
    throw Error(ErrorCode::not_graspable,
                "'" + request.object + "' is fixed in the scene; only free objects can be picked");
  }
  const auto gripper = gripper_geometry(*state->scene);
  // Only whether the shape has any grasp the jaw fits (a 422 before any search): pick_stages
  // generates and ranks them again for each base pose it tries, from that pose's shoulder.
  const auto grasps = planning::primitive_grasps(*object, gripper, scene->base_pose.translation());
  if (grasps.grasps.empty()) throw Error(ErrorCode::not_graspable, grasps.why_none);
  std::optional<planning::Grasp> given;
  if (request.grasp) {
    // The pads close on what lies between them: the tool centre point must be in the object.
    double away = std::numeric_limits<double>::infinity();
    for (const auto& shape : object->shapes) {
      away = std::min(away, planning::point_to_shape_distance(shape, object->pose,
                                                              request.grasp->translation()));
    }
    if (away > kGraspSlack) {
      throw Error(ErrorCode::invalid_goal, "the grasp's tool centre point is " + metres(away) +
                                               " from '" + request.object +
                                               "': it must be in the object, between the pads");
    }
    given = grasp_at(*request.grasp, gripper);
  }

  auto plan = std::make_shared<TaskPlan>();
  plan->kind = "pick";
  plan->object = request.object;
  plan->force = request.force;
  plan->timeout = request.timeout;
  StageSearch here;
  auto stages = pick_stages(scene, *object, gripper, given, settings_, here);
  plan->stage_count = 5;  // open, pre-grasp, approach, close, lift
  if (stages) {
    plan->stages = std::move(*stages);
    return start(plan, std::move(echo));
  }
  const ArmStages arm = [this, name = request.object, gripper, given, settings = settings_](
                            const planning::PlanningScenePtr& there, const IkHint& hint,
                            IkHint& found) -> std::optional<std::vector<Stage>> {
    refuse_if_stopping();
    const auto* object = there->find_object(name);
    if (object == nullptr) throw unknown_object(*there, name);
    StageSearch search;
    auto stages = pick_stages(there, *object, gripper, given, settings, search, hint);
    if (stages) found = (*stages)[1].joints;  // the pre-grasp
    return stages;
  };
  drive_first(
      *plan, scene, state->scene->robot.drive_limits(), "", object->pose.translation().head<2>(),
      arm, [this] { return motion_.planning_scene(); },
      "no grasp of '" + request.object + "' can be reached from where the base stands (" +
          here.summary() + ")");
  return start(plan, std::move(echo));
}

jobs::JobPtr TaskRunner::place(const PlaceRequest& request, nlohmann::json echo) {
  check_idle();
  const auto state = sim_.latest();
  const auto scene = motion_.planning_scene();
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
  const double half_height = half_height_of(held->shapes.front());
  const Eigen::Vector3d target(request.position[0], request.position[1], request.position[2]);
  std::string near = "no table under it";
  if (!on_a_surface(*scene, request.object, target, half_height, near)) {
    throw Error(ErrorCode::invalid_goal, "no surface under (" + metres(target.x()) + ", " +
                                             metres(target.y()) + ", " + metres(target.z()) +
                                             "): the object's bottom would be at " +
                                             metres(target.z() - half_height) + " (" + near + ")");
  }
  auto plan = std::make_shared<TaskPlan>();
  plan->kind = "place";
  plan->object = request.object;
  plan->timeout = request.timeout;
  plan->place_at = target;
  plan->stage_count = 4;  // transport, lower, release, retreat
  StageSearch here;
  if (auto stages = place_stages(scene, *held, target, settings_, here)) {
    plan->stages = std::move(*stages);
    return start(plan, std::move(echo));
  }
  const ArmStages arm = [this, name = request.object, target, settings = settings_](
                            const planning::PlanningScenePtr& there, const IkHint& hint,
                            IkHint& found) -> std::optional<std::vector<Stage>> {
    refuse_if_stopping();
    const auto* held = attached(*there, name);
    if (held == nullptr) {
      throw Error(ErrorCode::not_attached, "the gripper lost '" + name + "' on the way");
    }
    StageSearch search;
    auto stages = place_stages(there, *held, target, settings, search, hint);
    if (stages) found = stages->front().joints;  // above the place
    return stages;
  };
  drive_first(
      *plan, scene, state->scene->robot.drive_limits(), request.object, target.head<2>(), arm,
      [this] { return motion_.planning_scene(); },
      "placing '" + request.object + "' there is out of the arm's reach from where the " +
          "base stands" + (here.in_collision > 0 ? " (or only in collision)" : ""));
  return start(plan, std::move(echo));
}

jobs::JobPtr TaskRunner::start(const std::shared_ptr<const TaskPlan>& plan, nlohmann::json echo) {
  std::lock_guard lock(mutex_);
  refuse_unless_idle();                    // again: another task may have started during the checks
  if (thread_.joinable()) thread_.join();  // the last task's thread has finished its job
  const auto group = plan->after_drive ? MotionGroup::whole_body : MotionGroup::arm;
  auto job = jobs_.add(jobs::JobKind::task, group, std::move(echo));
  job->start();
  running_ = job;
  thread_ = std::thread([this, job, plan] {
    try {
      run_task(sim_, motion_, settings_, stopping_, job, *plan);
    } catch (const std::exception& error) {
      spdlog::error("task {}: {}", job->id(), error.what());
      job->fail(std::string("internal error: ") + error.what());
    }
  });
  return job;
}

}  // namespace porthos::tasks
