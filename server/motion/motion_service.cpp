#include "motion/motion_service.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <boost/asio/post.hpp>

#include "execution/arm_execution.hpp"
#include "motion/base_defaults.hpp"
#include "motion/base_path_monitor.hpp"
#include "motion/job_listener.hpp"
#include "motion/whole_body_listener.hpp"
#include "porthos/planning/swept_path.hpp"
#include "sim/command_checks.hpp"
#include "world/planning_scene_builder.hpp"

namespace porthos::motion {

namespace {

// m of travel between the execution-time checks of a plan's path.
constexpr double kExecutionCheckSpacing = 0.004;

// Beyond its own timeout a planner gets this long before the watchdog gives up on it.
constexpr std::chrono::milliseconds kWatchdogSlack{15000};

// s the arm of a whole-body motion may take to settle after its trajectory: the base's final
// correction onto its goal (a turn, a short drive, a turn) sways it meanwhile.
constexpr double kWholeBodySettleTimeout = 15.0;

std::chrono::milliseconds seconds(double s) {
  return std::chrono::milliseconds(static_cast<std::int64_t>(s * 1000.0));
}

std::string format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// The arm joints of a trajectory's columns (Error unknown_joint), checked against their position
// and velocity limits (Error out_of_range).
std::vector<std::size_t> check_arm_trajectory(const model::RobotLayout& robot,
                                              const ArmExecutionRequest& request) {
  const auto& t = request.trajectory;
  // A failed or cancelled plan carries no points: nothing to follow (and nothing to index).
  if (t.positions.empty() || request.joint_names.empty()) {
    throw Error(ErrorCode::empty, "the trajectory has no points or no joints to follow");
  }
  if (t.time.size() != t.positions.size()) {
    throw Error(ErrorCode::invalid_value, "the trajectory has " + std::to_string(t.time.size()) +
                                              " times for " + std::to_string(t.positions.size()) +
                                              " points");
  }
  std::vector<std::size_t> joints;
  for (const auto& name : request.joint_names) {
    const auto index = robot.joint_index(name);
    if (!index || robot.joints()[*index].group != model::JointGroup::arm) {
      throw Error(ErrorCode::unknown_joint, sim::unknown_arm_joint(robot, name));
    }
    joints.push_back(*index);
  }
  for (std::size_t k = 0; k < t.positions.size(); ++k) {
    if (t.positions[k].size() != joints.size()) {
      throw Error(ErrorCode::invalid_value,
                  "point " + std::to_string(k) + " has " + std::to_string(t.positions[k].size()) +
                      " positions for " + std::to_string(joints.size()) + " joints");
    }
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const auto& joint = robot.joints()[joints[j]];
      const double q = t.positions[k][j];
      if (q < joint.lower || q > joint.upper) {
        throw Error(ErrorCode::out_of_range,
                    "point " + std::to_string(k) + ": joint '" + joint.name + "' at " + format(q) +
                        " rad is outside its limits [" + format(joint.lower) + ", " +
                        format(joint.upper) + "] rad");
      }
      if (k == 0) continue;
      const double v = (q - t.positions[k - 1][j]) / (t.time[k] - t.time[k - 1]);
      if (std::abs(v) > joint.velocity * 1.05) {
        throw Error(ErrorCode::out_of_range, "point " + std::to_string(k) + ": joint '" +
                                                 joint.name + "' moves at " + format(std::abs(v)) +
                                                 " rad/s, faster than its limit of " +
                                                 format(joint.velocity) + " rad/s");
      }
    }
  }
  return joints;
}

// Error start_mismatch when the arm is not where the trajectory starts.
void check_arm_start(const sim::StateSnapshot& state, const std::vector<std::size_t>& joints,
                     const planning::Trajectory& trajectory) {
  double mismatch = 0.0;
  for (std::size_t k = 0; k < joints.size(); ++k) {
    mismatch = std::max(
        mismatch, std::abs(state.joints[joints[k]].position - trajectory.positions.front()[k]));
  }
  if (mismatch > MotionService::kArmStartTolerance) {
    throw Error(ErrorCode::start_mismatch, "the arm is " + format(mismatch) +
                                               " rad away from the trajectory's start; plan again "
                                               "from here");
  }
}

// Error plan_stale when the plan's path collides with the world as it is now: the path is
// checked with the plan's sources, unpadded (the padding was the planner's margin; the OctoMap's
// noise may have eaten into it since), at every point by the swept check.
void check_plan_still_clear(const planning::PlanningScenePtr& scene,
                            const planning::ArmPlanResult& plan) {
  auto options = plan.collision;
  options.padding = 0.0;
  // Its ends are known to be clear: near them the check may advance by finer steps, so a path
  // that ends a few mm from an object (a grasp's approach) is not refused for its own ends.
  std::vector<std::vector<double>> ends;
  if (!plan.path.empty()) ends = {plan.path.front(), plan.path.back()};
  planning::SweptPathChecker swept(scene, options, plan.variables, scene->current, ends,
                                   kExecutionCheckSpacing);
  if (!swept.clear_path(plan.path)) {
    throw Error(ErrorCode::plan_stale,
                "the world changed since planning (objects, the base or the OctoMap) and the "
                "path now collides; plan again");
  }
}

// Error start_mismatch when the base is not where a plan starts.
void check_base_start(const sim::StateSnapshot& state, const planning::Pose2D& start) {
  const double offset = std::hypot(state.base_pose.x - start.x, state.base_pose.y - start.y);
  if (offset > MotionService::kBaseStartTolerance) {
    throw Error(ErrorCode::start_mismatch, "the base is " + format(offset) +
                                               " m away from the plan's start; plan again "
                                               "from here");
  }
  const double turn = std::abs(std::remainder(state.base_pose.theta - start.theta, 2 * M_PI));
  if (turn > MotionService::kBaseStartHeadingTolerance) {
    throw Error(ErrorCode::start_mismatch, "the base heads " + format(turn) +
                                               " rad away from the plan's start heading; "
                                               "plan again from here");
  }
}

}  // namespace

MotionService::MotionService(sim::SimLoop& sim, perception::OctomapService& octomap,
                             jobs::JobManager& jobs, boost::asio::thread_pool& validation)
    : sim_(sim), octomap_(octomap), jobs_(jobs), validation_(validation) {}

planning::PlanningScenePtr MotionService::planning_scene() const {
  return world::build_planning_scene(*sim_.latest(), octomap_.latest()->tree);
}

void MotionService::post_checked(std::function<void()> work,
                                 std::function<void(const Error&)> failed) {
  if (pending_validations_->fetch_add(1) >= kMaxPendingValidations) {
    pending_validations_->fetch_sub(1);
    failed(
        Error(ErrorCode::queue_full, "too many requests are waiting to be checked; retry later"));
    return;
  }
  boost::asio::post(validation_, [work = std::move(work), failed = std::move(failed),
                                  pending = pending_validations_] {
    try {
      work();
    } catch (const Error& error) {
      failed(error);
    } catch (const std::exception& error) {
      failed(Error(ErrorCode::internal, error.what()));
    } catch (...) {
      failed(Error(ErrorCode::internal, "unknown failure"));
    }
    pending->fetch_sub(1);
  });
}

namespace {

// A plan job ends with its typed result whatever happened.
template <class PlanResult>
void finish_plan_job(jobs::Job& job, std::shared_ptr<const PlanResult> result) {
  if (result->success) {
    job.succeed(result);
  } else if (job.cancel_requested()) {
    job.cancelled("canceled while planning", result);
  } else {
    job.fail(result->error, result);
  }
}

}  // namespace

void MotionService::plan_arm(planning::PlanningScenePtr scene, planning::ArmPlanRequest request,
                             nlohmann::json echo, const Accepted& accepted) {
  post_checked(
      [this, scene = std::move(scene), request = std::move(request), echo = std::move(echo),
       accepted] {
        const auto problem = planning::prepare_arm_plan(scene, request);
        // Two attempts (the second with finer checks), each planning and simplifying.
        const auto budget =
            kWatchdogSlack + 2 * seconds(request.timeout + request.simplify_timeout);
        const auto work = [problem](jobs::Job& job) {
          finish_plan_job(job,
                          std::make_shared<const planning::ArmPlanResult>(planning::solve_arm_plan(
                              problem, [&job] { return job.cancel_requested(); })));
        };
        accepted(jobs_.submit(jobs::JobKind::plan, MotionGroup::arm, echo, work, budget));
      },
      [accepted](const Error& error) { accepted(error); });
}

void MotionService::plan_base(planning::PlanningScenePtr scene, planning::BasePlanRequest request,
                              nlohmann::json echo, const Accepted& accepted) {
  post_checked(
      [this, scene = std::move(scene), request = std::move(request), echo = std::move(echo),
       accepted] {
        const auto problem = planning::prepare_base_plan(scene, request);
        const auto budget = kWatchdogSlack + 2 * seconds(request.timeout);
        const auto work = [problem](jobs::Job& job) {
          finish_plan_job(
              job, std::make_shared<const planning::BasePlanResult>(planning::solve_base_plan(
                       problem, [&job] { return job.cancel_requested(); })));
        };
        accepted(jobs_.submit(jobs::JobKind::plan, MotionGroup::base, echo, work, budget));
      },
      [accepted](const Error& error) { accepted(error); });
}

void MotionService::plan_whole_body(planning::PlanningScenePtr scene,
                                    planning::WholeBodyPlanRequest request, nlohmann::json echo,
                                    const Accepted& accepted) {
  post_checked(
      [this, scene = std::move(scene), request = std::move(request), echo = std::move(echo),
       accepted] {
        const auto problem = planning::prepare_whole_body_plan(scene, request);
        // Base placement and planning within the timeout, then the shortcuts (not timed: the
        // watchdog's slack covers them).
        const auto budget = kWatchdogSlack + seconds(request.timeout + 1.0);
        const auto work = [problem](jobs::Job& job) {
          finish_plan_job(job, std::make_shared<const planning::WholeBodyPlanResult>(
                                   planning::solve_whole_body_plan(
                                       problem, [&job] { return job.cancel_requested(); })));
        };
        accepted(jobs_.submit(jobs::JobKind::plan, MotionGroup::whole_body, echo, work, budget));
      },
      [accepted](const Error& error) { accepted(error); });
}

void MotionService::execute_arm(ArmExecutionRequest request, nlohmann::json echo,
                                const Accepted& accepted) {
  const auto state = sim_.latest();
  std::vector<std::size_t> joints;
  try {
    joints = check_arm_trajectory(state->scene->robot, request);
    check_arm_start(*state, joints, request.trajectory);
  } catch (const Error& error) {
    accepted(error);
    return;
  }
  if (!request.plan) {
    start_arm(std::move(request), std::move(joints), std::move(echo), accepted);
    return;
  }
  auto shared = std::make_shared<ArmExecutionRequest>(std::move(request));
  post_checked(
      [this, shared, joints = std::move(joints), echo = std::move(echo), accepted] {
        check_plan_still_clear(planning_scene(), *shared->plan);
        start_arm(std::move(*shared), joints, echo, accepted);
      },
      [accepted](const Error& error) { accepted(error); });
}

void MotionService::start_arm(ArmExecutionRequest request, std::vector<std::size_t> joints,
                              nlohmann::json echo, const Accepted& accepted) {
  auto job = jobs_.add(jobs::JobKind::execute, MotionGroup::arm, std::move(echo));
  job->set_trace_columns(request.joint_names);
  auto execution = std::make_shared<std::unique_ptr<execution::ArmExecution>>(
      std::make_unique<execution::ArmExecution>(std::move(request.trajectory), std::move(joints),
                                                std::make_shared<ArmJobListener>(job)));
  const auto id = (*execution)->id();
  sim_.call(
      [execution](sim::Simulation& simulation) {
        simulation.start_arm_execution(std::move(*execution));
        return Done{};
      },
      [this, job, id, accepted](const Result<Done>& started) {
        if (!started.ok()) {
          jobs_.discard(job->id());
          accepted(started.error());
          return;
        }
        job->set_on_cancel([this, id] {
          sim_.tell([id](sim::Simulation& simulation) { simulation.cancel_arm_execution(id); });
        });
        accepted(job);
      });
}

void MotionService::start_base_monitor(const jobs::JobPtr& job, const BaseExecutionRequest& request,
                                       execution::ExecutionId id,
                                       std::shared_ptr<std::atomic<std::size_t>> path_index) {
  std::weak_ptr<jobs::Job> weak = job;
  start_base_path_monitor(validation_.get_executor(),
                          {[this] { return planning_scene(); }, request.plan, std::move(path_index),
                           [weak] {
                             const auto j = weak.lock();
                             return !j || jobs::finished(j->state());
                           },
                           [this, id](const std::string& reason) {
                             sim_.tell([reason, id](sim::Simulation& simulation) {
                               simulation.abort_base_execution(reason, id);
                             });
                           }});
}

void MotionService::execute_base(const BaseExecutionRequest& request, nlohmann::json echo,
                                 const Accepted& accepted) {
  try {
    check_base_start(*sim_.latest(), request.plan->path.front());
  } catch (const Error& error) {
    accepted(error);
    return;
  }
  auto job = jobs_.add(jobs::JobKind::execute, MotionGroup::base, std::move(echo));
  job->set_trace_columns({"x", "y", "theta"});
  auto execution = std::make_shared<std::unique_ptr<execution::BaseExecution>>(
      std::make_unique<execution::BaseExecution>(request.plan, request.settings,
                                                 std::make_shared<BaseJobListener>(job)));
  const auto id = (*execution)->id();
  auto path_index = (*execution)->path_index();
  sim_.call(
      [execution](sim::Simulation& simulation) {
        simulation.start_base_execution(std::move(*execution));
        return Done{};
      },
      [this, job, id, path_index, request, accepted](const Result<Done>& started) {
        if (!started.ok()) {
          jobs_.discard(job->id());
          accepted(started.error());
          return;
        }
        job->set_on_cancel([this, id] {
          sim_.tell([id](sim::Simulation& simulation) { simulation.cancel_base_execution(id); });
        });
        if (request.monitor) start_base_monitor(job, request, id, path_index);
        accepted(job);
      });
}

void MotionService::execute_whole_body(
    const std::shared_ptr<const planning::WholeBodyPlanResult>& plan, nlohmann::json echo,
    const Accepted& accepted) {
  const auto state = sim_.latest();
  ArmExecutionRequest arm{plan->arm_trajectory, plan->arm_joint_names, nullptr};
  std::vector<std::size_t> joints;
  try {
    joints = check_arm_trajectory(state->scene->robot, arm);
    check_arm_start(*state, joints, arm.trajectory);
    check_base_start(*state, plan->base->path.front());
  } catch (const Error& error) {
    accepted(error);
    return;
  }
  post_checked(
      [this, plan, joints = std::move(joints), echo = std::move(echo), accepted] {
        if (!planning::whole_body_path_clear(planning_scene(), *plan)) {
          throw Error(ErrorCode::plan_stale,
                      "the world changed since planning (objects, the base or the OctoMap) and "
                      "the path now collides; plan again");
        }
        start_whole_body(plan, joints, echo, accepted);
      },
      [accepted](const Error& error) { accepted(error); });
}

void MotionService::start_whole_body(
    const std::shared_ptr<const planning::WholeBodyPlanResult>& plan,
    std::vector<std::size_t> joints, nlohmann::json echo, const Accepted& accepted) {
  const model::DriveLimits limits = sim_.scene()->robot.drive_limits();
  ArmExecutionRequest arm{plan->arm_trajectory, plan->arm_joint_names, nullptr};
  auto job = jobs_.add(jobs::JobKind::execute, MotionGroup::whole_body, std::move(echo));
  job->set_trace_columns(arm.joint_names);
  // Filled before the halves can report: a failing half stops the other.
  auto ids = std::make_shared<std::pair<execution::ExecutionId, execution::ExecutionId>>();
  const auto stop_both = [this, ids] {
    sim_.tell([ids](sim::Simulation& simulation) {
      simulation.cancel_arm_execution(ids->first);
      simulation.cancel_base_execution(ids->second);
    });
  };
  auto listener = std::make_shared<WholeBodyListener>(job, stop_both);
  auto halves = std::make_shared<std::pair<std::unique_ptr<execution::ArmExecution>,
                                           std::unique_ptr<execution::BaseExecution>>>(
      std::make_unique<execution::ArmExecution>(std::move(arm.trajectory), std::move(joints),
                                                listener->arm(), kWholeBodySettleTimeout),
      std::make_unique<execution::BaseExecution>(
          plan->base, default_base_execution(plan->base, limits).settings, listener->base()));
  *ids = {halves->first->id(), halves->second->id()};
  sim_.call(
      [halves](sim::Simulation& simulation) {
        simulation.start_whole_body_execution(std::move(halves->first), std::move(halves->second));
        return Done{};
      },
      [this, job, stop_both, accepted](const Result<Done>& started) {
        if (!started.ok()) {
          jobs_.discard(job->id());
          accepted(started.error());
          return;
        }
        job->set_on_cancel(stop_both);
        accepted(job);
      });
}

}  // namespace porthos::motion
