#include <algorithm>
#include <cmath>

#include "motion/arm_execution.hpp"
#include "motion/base_execution.hpp"
#include "motion/base_path_monitor.hpp"
#include "motion/base_requests.hpp"
#include "motion/planning_scene_builder.hpp"
#include "porthos/api/planning_requests.hpp"
#include "porthos/planning/arm_planner.hpp"
#include "routes/routes.hpp"

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;
using http::Response;

namespace {

constexpr double kStartTolerance = 0.05;  // rad: the arm must be where the trajectory starts

// Reports an arm execution into its job (called on the simulation thread).
class JobListener : public motion::ExecutionListener {
 public:
  explicit JobListener(jobs::JobPtr job) : job_(std::move(job)) {}

  void started(double sim_time) override {
    job_->start();
    start_time_ = sim_time;
  }
  void progress(double fraction, double tracking_error) override {
    job_->set_progress({{"fraction", fraction}, {"tracking_error", tracking_error}});
  }
  void sample(double t, const std::vector<double>& desired,
              const std::vector<double>& actual) override {
    job_->add_trace(t, desired, actual);
  }
  void finished(const motion::ExecutionOutcome& outcome) override {
    nlohmann::json result = {{"duration", outcome.duration},
                             {"trajectory_duration", outcome.trajectory_duration},
                             {"goal_error", outcome.goal_error},
                             {"max_tracking_error", outcome.max_tracking_error},
                             {"rms_tracking_error", outcome.rms_tracking_error},
                             {"contacts", outcome.contacts},
                             {"started_at_sim_time", start_time_}};
    switch (outcome.status) {
      case motion::ExecutionOutcome::Status::succeeded: job_->succeed(result); break;
      case motion::ExecutionOutcome::Status::canceled: job_->cancelled("canceled", result); break;
      case motion::ExecutionOutcome::Status::failed: job_->fail(outcome.error, result); break;
    }
  }

 private:
  jobs::JobPtr job_;
  double start_time_ = 0.0;
};

// An explicit trajectory from the request, velocities and accelerations estimated when missing.
planning::Trajectory trajectory_of(const api::TrajectorySpec& spec) {
  planning::Trajectory t;
  t.time = spec.time;
  t.positions = spec.positions;
  const std::size_t n = spec.time.size();
  const std::size_t dof = spec.joint_names.size();
  t.velocities = spec.velocities;
  if (t.velocities.empty()) {
    t.velocities.assign(n, std::vector<double>(dof, 0.0));
    for (std::size_t k = 1; k + 1 < n; ++k) {
      for (std::size_t j = 0; j < dof; ++j) {
        t.velocities[k][j] = (spec.positions[k + 1][j] - spec.positions[k - 1][j]) /
                             (spec.time[k + 1] - spec.time[k - 1]);
      }
    }
  }
  t.accelerations.assign(n, std::vector<double>(dof, 0.0));
  for (std::size_t k = 1; k + 1 < n; ++k) {
    for (std::size_t j = 0; j < dof; ++j) {
      t.accelerations[k][j] = (t.velocities[k + 1][j] - t.velocities[k - 1][j]) /
                              (spec.time[k + 1] - spec.time[k - 1]);
    }
  }
  return t;
}

// Checks an explicit trajectory against the arm's joints and limits (422).
void check_trajectory(const sim::Scene& scene, const api::TrajectorySpec& spec) {
  for (const auto& name : spec.joint_names) {
    const auto* joint = scene.robot.find_joint(name);
    if (joint == nullptr || joint->group != sim::JointGroup::arm) {
      throw api::unprocessable("unknown arm joint '" + name + "'", "unknown_joint");
    }
  }
  for (std::size_t k = 0; k < spec.positions.size(); ++k) {
    for (std::size_t j = 0; j < spec.joint_names.size(); ++j) {
      const auto* joint = scene.robot.find_joint(spec.joint_names[j]);
      const double q = spec.positions[k][j];
      if (q < joint->lower || q > joint->upper) {
        throw api::unprocessable("point " + std::to_string(k) + ": joint '" + joint->name +
                                     "' outside its limits",
                                 "out_of_range");
      }
      if (k > 0) {
        const double v = (q - spec.positions[k - 1][j]) / (spec.time[k] - spec.time[k - 1]);
        if (std::abs(v) > joint->velocity * 1.05) {
          throw api::unprocessable("point " + std::to_string(k) + ": joint '" + joint->name +
                                       "' faster than its velocity limit",
                                   "out_of_range");
        }
      }
    }
  }
}

// Reports a base execution into its job (called on the simulation thread).
class BaseJobListener : public motion::BaseExecutionListener {
 public:
  explicit BaseJobListener(jobs::JobPtr job) : job_(std::move(job)) {}

  void started(double sim_time) override {
    job_->start();
    start_time_ = sim_time;
  }
  void progress(double fraction, double cross_track_error, const std::string& phase) override {
    job_->set_progress(
        {{"fraction", fraction}, {"cross_track_error", cross_track_error}, {"phase", phase}});
  }
  void sample(double t, const planning::Pose2D& desired, const planning::Pose2D& actual) override {
    job_->add_trace(t, {desired.x, desired.y, desired.theta}, {actual.x, actual.y, actual.theta});
  }
  void finished(const motion::BaseExecutionOutcome& outcome) override {
    nlohmann::json result = {{"duration", outcome.duration},
                             {"trajectory_duration", outcome.trajectory_duration},
                             {"final_pose", motion::pose_json(outcome.final_pose)},
                             {"position_error", outcome.position_error},
                             {"yaw_error", outcome.yaw_error},
                             {"max_cross_track_error", outcome.max_cross_track_error},
                             {"rms_cross_track_error", outcome.rms_cross_track_error},
                             {"contacts", outcome.contacts},
                             {"started_at_sim_time", start_time_}};
    switch (outcome.status) {
      case motion::BaseExecutionOutcome::Status::succeeded: job_->succeed(result); break;
      case motion::BaseExecutionOutcome::Status::canceled:
        job_->cancelled("canceled", result);
        break;
      case motion::BaseExecutionOutcome::Status::failed: job_->fail(outcome.error, result); break;
    }
  }

 private:
  jobs::JobPtr job_;
  double start_time_ = 0.0;
};

constexpr double kBaseStartTolerance = 0.10;  // m: the base must be where the plan starts

void execute_base(Context& context, const api::Json& body, const api::ExecuteRequest& spec,
                  const std::shared_ptr<const planning::BasePlanResult>& plan,
                  const Responder& respond) {
  const auto state = context.sim.latest();
  const auto request =
      motion::base_execution_request(spec, *plan, state->scene->robot.drive_limits());
  const auto& start = plan->path.front();
  const double offset = std::hypot(state->base_pose.x - start.x, state->base_pose.y - start.y);
  if (offset > kBaseStartTolerance) {
    throw api::conflict("the base is " + std::to_string(offset) +
                            " m away from the plan's start; plan again from here",
                        "start_mismatch");
  }
  auto job = context.jobs.create("execute", "base", body);
  job->set_trace_joints({"x", "y", "theta"});
  auto execution = std::make_shared<std::unique_ptr<motion::BaseExecution>>(
      std::make_unique<motion::BaseExecution>(plan, request.settings,
                                              std::make_shared<BaseJobListener>(job)));
  const auto path_index = (*execution)->path_index();
  const void* which = path_index.get();  // names this execution in the simulation thread
  job->set_on_cancel([&context, which] {
    context.sim.submit(
        [which](sim::Simulation& simulation) {
          simulation.cancel_base_execution(which);
          return nlohmann::json::object();
        },
        nullptr);
  });
  const bool wait = spec.wait;
  const bool monitor = request.monitor;
  context.sim.submit(
      [execution](sim::Simulation& simulation) {
        simulation.start_base_execution(std::move(*execution));
        return nlohmann::json::object();
      },
      [&context, job, plan, path_index, which, wait, monitor, respond](sim::CommandReply reply) {
        if (reply.error) {
          context.jobs.discard(job->id());
          respond(Response::error(*reply.error));
          return;
        }
        if (monitor) {
          std::weak_ptr<jobs::Job> weak = job;
          motion::start_base_path_monitor(
              context.validation.get_executor(),
              {[&context] { return current_planning_scene(context); }, plan, path_index,
               [weak] {
                 const auto j = weak.lock();
                 return !j || jobs::finished(j->state());
               },
               [&context, which](const std::string& reason) {
                 context.sim.submit(
                     [reason, which](sim::Simulation& simulation) {
                       simulation.abort_base_execution(reason, which);
                       return nlohmann::json::object();
                     },
                     nullptr);
               }});
        }
        if (!wait) {
          respond(Response::json(job->to_json(), 202));
          return;
        }
        job->on_finished([respond](const jobs::Job& done) {
          respond(Response::json(done.to_json()));
        });
      });
}

}  // namespace

void add_execute_routes(http::Router& router, Context& context) {
  router.add(Method::post, "/v1/execute", [&context](const Request& request, Responder respond) {
    const auto body = json_body(request);
    const auto spec = api::parse_execute(body);
    const auto state = context.sim.latest();
    const sim::Scene& scene = *state->scene;

    planning::Trajectory trajectory;
    std::vector<std::string> names;
    if (spec.plan) {
      const auto plan = context.jobs.find(*spec.plan);
      if (!plan || plan->kind() != "plan") {
        throw api::not_found("no plan job '" + *spec.plan + "'", "unknown_plan");
      }
      if (!jobs::finished(plan->state())) {
        throw api::conflict("plan " + plan->id() + " is still " + jobs::to_string(plan->state()),
                            "plan_not_ready");
      }
      if (plan->state() != jobs::JobState::succeeded) {
        throw api::unprocessable("plan " + plan->id() + " " + jobs::to_string(plan->state()) +
                                     ": nothing to execute",
                                 "plan_failed");
      }
      if (plan->group() == "base") {
        if (spec.group == "arm") {
          throw api::unprocessable("plan " + plan->id() + " is a base plan, not an arm plan",
                                   "wrong_group");
        }
        execute_base(context, body, spec, plan->base_plan(), respond);
        return;
      }
      if (spec.group == "base") {
        throw api::unprocessable("plan " + plan->id() + " is not a base plan", "wrong_group");
      }
      if (!spec.controller.empty()) {
        throw api::unprocessable("'controller' applies to base plans; plan " + plan->id() +
                                     " is an arm plan",
                                 "wrong_group");
      }
      const auto result = plan->arm_plan();
      if (plan->state() != jobs::JobState::succeeded || !result) {
        throw api::unprocessable("plan " + plan->id() + " " + jobs::to_string(plan->state()) +
                                     ": nothing to execute",
                                 "plan_failed");
      }
      trajectory = result->trajectory;
      names = result->joint_names;
    } else {
      if (spec.group == "base" || !spec.controller.empty()) {
        throw api::unprocessable("explicit trajectories are for the arm; the base executes plans",
                                 "wrong_group");
      }
      check_trajectory(scene, *spec.trajectory);
      trajectory = trajectory_of(*spec.trajectory);
      names = spec.trajectory->joint_names;
    }
    std::vector<std::size_t> joints;
    double mismatch = 0.0;
    for (std::size_t k = 0; k < names.size(); ++k) {
      const auto index = scene.robot.joint_index(names[k]);
      if (!index) throw api::unprocessable("unknown joint '" + names[k] + "'", "unknown_joint");
      joints.push_back(*index);
      mismatch = std::max(mismatch,
                          std::abs(state->joints[*index].position - trajectory.positions.front()[k]));
    }
    if (mismatch > kStartTolerance) {
      throw api::conflict("the arm is " + std::to_string(mismatch) +
                              " rad away from the trajectory's start; plan again from here",
                          "start_mismatch");
    }

    auto job = context.jobs.create("execute", "arm", body);
    job->set_trace_joints(names);
    auto execution = std::make_shared<std::unique_ptr<motion::ArmExecution>>(
        std::make_unique<motion::ArmExecution>(trajectory, joints,
                                               std::make_shared<JobListener>(job)));
    job->set_on_cancel([&context] {
      context.sim.submit(
          [](sim::Simulation& simulation) {
            simulation.cancel_arm_execution();
            return nlohmann::json::object();
          },
          nullptr);
    });
    const bool wait = spec.wait;
    context.sim.submit(
        [execution](sim::Simulation& simulation) {
          simulation.start_arm_execution(std::move(*execution));
          return nlohmann::json::object();
        },
        [&context, job, wait, respond](sim::CommandReply reply) {
          if (reply.error) {
            context.jobs.discard(job->id());
            respond(Response::error(*reply.error));
            return;
          }
          if (!wait) {
            respond(Response::json(job->to_json(), 202));
            return;
          }
          job->on_finished([respond](const jobs::Job& done) {
            respond(Response::json(done.to_json()));
          });
        });
  });

  router.add(Method::get, "/v1/jobs/{id}/trace",
             [&context](const Request& request, Responder respond) {
               const auto job = context.jobs.find(request.params.at("id"));
               if (!job) throw api::not_found("no job '" + request.params.at("id") + "'", "unknown_job");
               if (job->kind() != "execute") {
                 throw api::not_found("job " + job->id() + " is a " + job->kind() +
                                          " job: only executions have traces",
                                      "no_trace");
               }
               respond(Response::json(job->trace_json()));
             });
}

}  // namespace porthos::routes
