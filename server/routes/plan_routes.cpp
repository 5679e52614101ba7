#include <boost/asio/post.hpp>

#include "motion/arm_requests.hpp"
#include "motion/base_requests.hpp"
#include "motion/planning_scene_builder.hpp"
#include "porthos/api/planning_requests.hpp"
#include "porthos/planning/base_planner.hpp"
#include "porthos/planning/ik.hpp"
#include "porthos/planning/planners.hpp"
#include "routes/routes.hpp"

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;
using http::Response;

namespace {

nlohmann::json job_summary(const jobs::Job& job) {
  auto full = job.to_json();
  full.erase("request");
  full.erase("result");
  return full;
}

api::ApiError plan_error(const planning::PlanRequestError& error) {
  return api::unprocessable(error.what(), error.code());
}

// What a planning worker ends with: the job's result JSON, and why it failed.
struct PlanOutcome {
  bool success = false;
  std::string error;
  nlohmann::json json;
};

// Queues a validated plan: `solve` runs in a planning worker (and keeps its typed result on the
// job); the job then succeeds, fails or is canceled. Answers 202 at once, or with the finished
// job when `wait`, or 429 when the queue is full.
void queue_plan(Context& context, const jobs::JobPtr& job, bool wait, const Responder& respond,
                std::function<PlanOutcome(jobs::Job&)> solve) {
  const bool queued = context.jobs.run(job, [solve, wait, respond](jobs::Job& running) {
    auto outcome = solve(running);
    if (outcome.success) {
      running.succeed(std::move(outcome.json));
    } else if (running.cancel_requested()) {
      running.cancelled("canceled while planning", std::move(outcome.json));
    } else {
      running.fail(outcome.error, std::move(outcome.json));
    }
    if (wait) respond(Response::json(running.to_json()));
  });
  if (!queued) {
    respond(Response::error(api::too_many_requests(
        "the planning queue is full (" + std::to_string(context.jobs.queue_capacity()) +
            " jobs); retry later",
        "queue_full")));
    return;
  }
  if (!wait) respond(Response::json(job->to_json(), 202));
}

void plan_arm(Context& context, const api::Json& body, const api::PlanRequest& spec,
              const Responder& respond) {
  const auto scene = current_planning_scene(context);
  const auto plan_request = motion::arm_plan_request(spec, *scene);
  auto job = context.jobs.create("plan", spec.group, body);
  boost::asio::post(context.validation, [&context, job, scene, plan_request, wait = spec.wait,
                                        respond]() {
    planning::ArmPlanProblemPtr problem;
    try {
      problem = planning::prepare_arm_plan(scene, plan_request);
    } catch (const planning::PlanRequestError& error) {
      context.jobs.discard(job->id());
      respond(Response::error(plan_error(error)));
      return;
    }
    queue_plan(context, job, wait, respond, [problem](jobs::Job& running) {
      const auto result = std::make_shared<const planning::ArmPlanResult>(
          planning::solve_arm_plan(problem, [&running] { return running.cancel_requested(); }));
      if (result->success) running.set_arm_plan(result);
      return PlanOutcome{result->success, result->error, motion::plan_result_json(*result)};
    });
  });
}

void plan_base(Context& context, const api::Json& body, const api::PlanRequest& spec,
               const Responder& respond) {
  const auto state = context.sim.latest();
  const auto plan_request =
      motion::base_plan_request(spec, body, state->scene->robot.drive_limits());
  const auto scene = current_planning_scene(context);
  auto job = context.jobs.create("plan", "base", body);
  boost::asio::post(context.validation, [&context, job, scene, plan_request, wait = spec.wait,
                                        respond]() {
    planning::BasePlanProblemPtr problem;
    try {
      problem = planning::prepare_base_plan(scene, plan_request);
    } catch (const planning::PlanRequestError& error) {
      context.jobs.discard(job->id());
      respond(Response::error(plan_error(error)));
      return;
    }
    queue_plan(context, job, wait, respond, [problem](jobs::Job& running) {
      const auto result = std::make_shared<const planning::BasePlanResult>(
          planning::solve_base_plan(problem, [&running] { return running.cancel_requested(); }));
      if (result->success) running.set_base_plan(result);
      return PlanOutcome{result->success, result->error,
                         result->success ? motion::base_plan_result_json(*result)
                                         : nlohmann::json{{"planner", result->planner},
                                                          {"mode", result->mode},
                                                          {"planning_time", result->planning_time},
                                                          {"states_sampled", result->states_sampled}}};
    });
  });
}

}  // namespace

void add_plan_routes(http::Router& router, Context& context) {
  router.add(Method::post, "/v1/plan", [&context](const Request& request, Responder respond) {
    const auto body = json_body(request);
    const auto spec = api::parse_plan(body);
    if (spec.group == "base") {
      plan_base(context, body, spec, respond);
    } else if (spec.group == "arm") {
      if (spec.pose2d) {
        throw api::unprocessable("'pose2d' goals are for the base (group 'base')", "invalid_goal");
      }
      plan_arm(context, body, spec, respond);
    } else {
      throw api::unprocessable("group '" + spec.group + "' cannot be planned (use 'arm' or 'base')",
                               "unknown_group");
    }
  });

  router.add(Method::get, "/v1/jobs", [&context](const Request&, Responder respond) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& job : context.jobs.list()) list.push_back(job_summary(*job));
    respond(Response::json({{"jobs", list},
                            {"workers", context.jobs.workers()},
                            {"queued", context.jobs.queued()},
                            {"queue_capacity", context.jobs.queue_capacity()}}));
  });

  router.add(Method::get, "/v1/jobs/{id}", [&context](const Request& request, Responder respond) {
    const auto job = context.jobs.find(request.params.at("id"));
    if (!job) throw api::not_found("no job '" + request.params.at("id") + "'", "unknown_job");
    respond(Response::json(job->to_json()));
  });

  router.add(Method::del, "/v1/jobs/{id}", [&context](const Request& request, Responder respond) {
    const auto job = context.jobs.find(request.params.at("id"));
    if (!job) throw api::not_found("no job '" + request.params.at("id") + "'", "unknown_job");
    if (jobs::finished(job->state())) {
      throw api::conflict("job " + job->id() + " has already " + jobs::to_string(job->state()),
                          "job_finished");
    }
    job->request_cancel();
    respond(Response::json(job->to_json(), 202));
  });

  router.add(Method::get, "/v1/planners", [](const Request&, Responder respond) {
    respond(Response::json({{"arm", planning::geometric_planner_names()},
                            {"base", planning::kinodynamic_planner_names()},
                            {"base_geometric", planning::geometric_planner_names()},
                            {"base_modes", {"control", "dubins", "reeds_shepp"}},
                            {"base_controllers", {"smooth", "waypoint"}}}));
  });

  router.add(Method::post, "/v1/ik", [&context](const Request& request, Responder respond) {
    const auto spec = api::parse_ik(json_body(request));
    const auto scene = current_planning_scene(context);
    if (!scene->robot->groups().count(spec.group)) {
      throw api::unprocessable("unknown group '" + spec.group + "'", "unknown_group");
    }
    boost::asio::post(context.validation, [scene, spec, respond] {
      const auto& vars = scene->robot->group(spec.group);
      planning::IkRequest ik;
      ik.target = motion::pose_in_root(spec.pose, *scene);
      ik.position_tolerance = spec.pose.position_tolerance;
      ik.orientation_tolerance = spec.pose.orientation_tolerance;
      ik.orientation = spec.pose.orientation_given;
      ik.max_solutions = spec.max_solutions;
      ik.timeout = spec.timeout;
      ik.seed = spec.seed.value_or(1);
      std::shared_ptr<planning::CollisionChecker> checker;
      if (spec.check_collisions) {
        auto options = motion::collision_options(spec.collision.value_or(api::CollisionSpec{}));
        options.moving_variables = vars;
        checker = std::make_shared<planning::CollisionChecker>(scene, options);
        ik.accept = [checker](const planning::JointVector& q) { return checker->valid(q); };
      }
      const auto result = planning::solve_ik(*scene->robot, vars, scene->current, ik);
      if (result.solutions.empty()) {
        const bool collides = result.rejected > 0;
        respond(Response::error(api::unprocessable(
            collides ? "the pose is reachable only in collision"
                     : "the pose is unreachable (closest " +
                           std::to_string(result.position_error * 1000.0) + " mm, " +
                           std::to_string(result.orientation_error) + " rad off)",
            collides ? "goal_in_collision" : "goal_unreachable")));
        return;
      }
      nlohmann::json solutions = nlohmann::json::array();
      for (const auto& q : result.solutions) {
        nlohmann::json joints = nlohmann::json::object();
        for (int v : vars) joints[scene->robot->variables()[v].name] = q[v];
        solutions.push_back(joints);
      }
      respond(Response::json({{"solutions", solutions},
                              {"position_error", result.position_error},
                              {"orientation_error", result.orientation_error},
                              {"attempts", result.attempts}}));
    });
  });

  router.add(Method::post, "/v1/collision/check",
             [&context](const Request& request, Responder respond) {
               const auto spec = api::parse_collision_check(json_body(request));
               const auto scene = current_planning_scene(context);
               std::vector<int> movable = scene->robot->group("arm");
               const auto& gripper = scene->robot->group("gripper");
               movable.insert(movable.end(), gripper.begin(), gripper.end());
               const auto q = motion::with_joints(*scene, spec.joints, movable);
               auto options = motion::collision_options(spec.collision);
               options.moving_variables = movable;
               planning::CollisionChecker checker(scene, options);
               const bool valid = checker.valid(q);
               nlohmann::json contacts = nlohmann::json::array();
               if (!valid) {
                 for (const auto& c : checker.contacts(q, spec.max_contacts)) {
                   contacts.push_back({{"a", c.first},
                                       {"b", c.second},
                                       {"position", {c.position.x(), c.position.y(), c.position.z()}},
                                       {"depth", c.depth}});
                 }
               }
               const auto clearance = checker.clearance(q);
               nlohmann::json out = {{"valid", valid},
                                     {"min_distance", std::isfinite(clearance.distance)
                                                          ? clearance.distance
                                                          : 1e9},
                                     {"contacts", contacts}};
               if (!clearance.first.empty()) {
                 out["closest"] = {{"a", clearance.first}, {"b", clearance.second}};
               }
               respond(Response::json(out));
             });
}

}  // namespace porthos::routes
