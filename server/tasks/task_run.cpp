#include "tasks/task_run.hpp"

#include <algorithm>
#include <cmath>
#include <future>
#include <thread>

#include "motion/base_defaults.hpp"
#include "porthos/planning/kinematics.hpp"
#include "tasks/task_stages.hpp"

namespace porthos::tasks {

using planning::Isometry;

namespace {

constexpr double kTaskDrivePositionTolerance = 0.03;  // m
constexpr double kTaskDriveYawTolerance = 0.02;       // rad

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
    std::vector<Stage> stages = plan_.stages;
    for (std::size_t i = 0; i < stages.size(); ++i) {
      const Stage stage = stages[i];
      if (cancelled()) return finish(jobs::JobState::canceled, "canceled before " + stage.name);
      if (overdue()) return finish(jobs::JobState::failed, timed_out("before " + stage.name));
      job_->set_progress(
          jobs::TaskProgress{stage.name, i, std::max(plan_.stage_count, stages.size()), 0.0});
      jobs::TaskStage done;
      done.name = stage.name;
      done.sim_time_start = sim_.latest()->sim_time;
      std::string error;
      jobs::JobState outcome = run_stage(stage, done, error);
      if (!error.empty() && outcome == jobs::JobState::succeeded) outcome = jobs::JobState::failed;
      if (outcome == jobs::JobState::succeeded && stage.kind == Stage::Kind::drive) {
        outcome = after_drive(stages, error);
      }
      // A sub-job the task cancelled because it ran out of time: a timeout, not a cancel.
      if (outcome != jobs::JobState::succeeded && overdue() && !cancelled()) {
        outcome = jobs::JobState::failed;
        error = timed_out("in " + stage.name);
      }
      done.state = outcome;
      done.error = error;
      done.sim_time_end = sim_.latest()->sim_time;
      report_->stages.push_back(done);
      if (outcome != jobs::JobState::succeeded) return finish(outcome, error);
    }
    finish(jobs::JobState::succeeded, "");
  }

 private:
  static constexpr std::chrono::milliseconds kPoll{5};

  // Where the base stopped, the arm's stages are checked again (or the base placed once more),
  // and appended to `stages`; a refusal fails the drive's stage.
  jobs::JobState after_drive(std::vector<Stage>& stages, std::string& error) const {
    if (!plan_.after_drive) return jobs::JobState::succeeded;
    if (cancelled()) {
      error = "canceled after driving";
      return jobs::JobState::canceled;
    }
    try {
      const auto more = plan_.after_drive([this] { return cancelled(); });
      stages.insert(stages.end(), more.begin(), more.end());
      return jobs::JobState::succeeded;
    } catch (const std::exception& refused) {  // Error, or IK's and OMPL's own
      // A cancel (or the server's stop, refused as unavailable) during the search is a cancel.
      if (cancelled()) {
        error = "canceled after driving, while checking the arm's stages";
        return jobs::JobState::canceled;
      }
      error = "after driving: " + std::string(refused.what());
      return jobs::JobState::failed;
    }
  }

  jobs::JobState run_stage(const Stage& stage, jobs::TaskStage& done, std::string& error) const {
    const double max_opening = sim_.latest()->scene->robot.max_gripper_opening();
    switch (stage.kind) {
      case Stage::Kind::note:
        done.figures = stage.figures;
        return jobs::JobState::succeeded;
      case Stage::Kind::open:
        error = gripper(max_opening, [&](const sim::StateSnapshot& s) {
          return s.holding.empty() && s.gripper_opening > max_opening - 5e-4;
        });
        return jobs::JobState::succeeded;
      case Stage::Kind::close:
        error = gripper(0.0, [&](const sim::StateSnapshot& s) {
          return s.grasped && s.holding == plan_.object;
        });
        return jobs::JobState::succeeded;
      case Stage::Kind::drive:
        return drive_stage(stage, done, error);
      case Stage::Kind::move:
      case Stage::Kind::line:
        break;
    }
    return motion_stage(stage, done, error);
  }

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
  // kTaskStopWait, then leaves the job to the shutdown.
  jobs::JobView wait_for(const jobs::JobPtr& sub) const {
    bool forwarded = false;
    std::optional<std::chrono::steady_clock::time_point> stop_seen;
    while (!jobs::finished(sub->state())) {
      if (!forwarded && (cancelled() || overdue())) {
        sub->request_cancel();
        forwarded = true;
      }
      if (stopping_ && !stop_seen) stop_seen = std::chrono::steady_clock::now();
      if (stop_seen && std::chrono::steady_clock::now() - *stop_seen > kTaskStopWait) break;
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

  // Submits a plan or an execution and waits for its job to end: its final view, or nullopt
  // with `error` set when MotionService refused it.
  template <class Submit>
  std::optional<jobs::JobView> submit_and_wait(const Stage& stage, const Submit& submit,
                                               std::string& error) const {
    auto job = accepted(submit);
    if (!job.ok()) {
      error = stage.name + ": " + job.error().what();
      return std::nullopt;
    }
    return wait_for(job.value());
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
      if (planned.ok() || planned.error().code() != ErrorCode::start_within_padding) break;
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
    if (plan_view.state != jobs::JobState::succeeded) return ended(plan_view, stage, error);
    if (result == nullptr || !*result) return no_plan(stage, error);
    done.figures["path_length"] = (*result)->ee_path_length;
    if ((*result)->planner == "cartesian") done.figures["fraction"] = (*result)->fraction;
    const auto run_view = submit_and_wait(
        stage,
        [&](const motion::MotionService::Accepted& reply) {
          motion_.execute_arm({(*result)->trajectory, (*result)->joint_names, *result}, echo,
                              reply);
        },
        error);
    if (!run_view) return jobs::JobState::failed;
    if (const auto* outcome = std::get_if<execution::ArmExecutionOutcome>(&run_view->result)) {
      done.execution_time = outcome->duration;
      done.figures["max_tracking_error"] = outcome->max_tracking_error;
    }
    return ended(*run_view, stage, error);
  }

  static jobs::JobState no_plan(const Stage& stage, std::string& error) {
    error = stage.name + ": the plan job ended without a plan";
    return jobs::JobState::failed;
  }

  // The stage's outcome from the job it waited for; its error, unless it succeeded.
  // A plan job that ends cancelled or failed may still hold a result (its partial path): only
  // a succeeded one is executed.
  static jobs::JobState ended(const jobs::JobView& view, const Stage& stage, std::string& error) {
    if (view.state == jobs::JobState::succeeded) return jobs::JobState::succeeded;
    error = stage.name + ": " + view.error;
    return view.state == jobs::JobState::canceled ? jobs::JobState::canceled
                                                  : jobs::JobState::failed;
  }

  // Plans the base's way to the stage's goal with the arm as it stands (Reeds-Shepp curves: the
  // base may back away from a table, and follows them exactly), and drives it there.
  jobs::JobState drive_stage(const Stage& stage, jobs::TaskStage& done, std::string& error) const {
    const model::DriveLimits limits = sim_.latest()->scene->robot.drive_limits();  // a copy: the
    // snapshot holding the scene is gone at the end of this line
    const auto request = task_drive_request(stage.drive_to, limits);
    const nlohmann::json echo = {{"task", job_->id()}, {"stage", stage.name}};
    const auto plan_view = submit_and_wait(
        stage,
        [&](const motion::MotionService::Accepted& reply) {
          motion_.plan_base(motion_.planning_scene(), request, echo, reply);
        },
        error);
    if (!plan_view) return jobs::JobState::failed;
    const auto* result =
        std::get_if<std::shared_ptr<const planning::BasePlanResult>>(&plan_view->result);
    if (plan_view->state != jobs::JobState::succeeded) return ended(*plan_view, stage, error);
    if (result == nullptr || !*result) return no_plan(stage, error);
    done.planning_time = (*result)->planning_time + (*result)->simplify_time;
    done.figures["path_length"] = (*result)->path_length;
    auto execution = motion::default_base_execution(*result, limits);
    // The arm's stages are checked again where the base stops, so it need not stop as close as
    // a client's default asks: the final correction turns in place to face a goal a centimetre
    // to the side, and turning in place beside a table may hit it.
    execution.settings.position_tolerance = kTaskDrivePositionTolerance;
    execution.settings.yaw_tolerance = kTaskDriveYawTolerance;
    const auto run_view = submit_and_wait(
        stage,
        [&](const motion::MotionService::Accepted& reply) {
          motion_.execute_base(execution, echo, reply);
        },
        error);
    if (!run_view) return jobs::JobState::failed;
    if (const auto* outcome = std::get_if<execution::BaseExecutionOutcome>(&run_view->result)) {
      done.execution_time = outcome->duration;
      done.figures["position_error"] = outcome->position_error;
      done.figures["yaw_error"] = outcome->yaw_error;
      done.figures["max_cross_track_error"] = outcome->max_cross_track_error;
    }
    return ended(*run_view, stage, error);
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

planning::BasePlanRequest task_drive_request(const planning::Pose2D& goal,
                                             const model::DriveLimits& limits) {
  auto request = motion::default_base_plan(goal, limits);
  request.mode = planning::BasePlanRequest::Mode::reeds_shepp;
  request.reverse = true;
  request.seed = 1;
  request.timeout = 10.0;
  // Carrying, and backing away from tables: at the drive's full 1 m/s in reverse the tracking
  // loses the path (0.5 m off, spinning); at half of it, it keeps within centimetres.
  request.max_v = request.limits.max_v = std::min(kTaskDriveSpeed, limits.max_v);
  return request;
}

void run_task(sim::SimLoop& sim, motion::MotionService& motion, const TaskSettings& settings,
              const std::atomic<bool>& stopping, const jobs::JobPtr& job, const TaskPlan& plan) {
  TaskRun(sim, motion, settings, stopping, job, plan).run();
}

}  // namespace porthos::tasks
