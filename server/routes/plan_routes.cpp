#include <boost/asio/post.hpp>

#include "porthos/api/planning_requests.hpp"
#include "porthos/api/query_input.hpp"
#include "porthos/planning/ik.hpp"
#include "porthos/planning/planners.hpp"
#include "routes/arm_requests.hpp"
#include "routes/job_views.hpp"
#include "routes/plan_requests.hpp"
#include "routes/routes.hpp"

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;
using http::Response;

namespace {

void post_plan(Context& context, const Request& request, const Responder& respond) {
  api::QueryReader query(request.query);
  const auto asked = query.string("fields");
  const auto fields = asked ? parse_fields(*asked) : FieldSelection{};
  query.finish();
  const auto body = json_body(request);
  const auto spec = parse_plan_body(body);
  auto scene = context.motion.planning_scene();
  auto plan_request =
      planner_request(spec, body, *scene, context.sim.scene()->robot.drive_limits());
  const auto accepted = respond_job(respond, spec.wait, fields);
  switch (spec.group) {
    case MotionGroup::arm:
      context.motion.plan_arm(std::move(scene),
                              std::get<planning::ArmPlanRequest>(std::move(plan_request)), body,
                              accepted);
      return;
    case MotionGroup::base:
      context.motion.plan_base(std::move(scene),
                               std::get<planning::BasePlanRequest>(std::move(plan_request)), body,
                               accepted);
      return;
    case MotionGroup::whole_body:
      context.motion.plan_whole_body(
          std::move(scene), std::get<planning::WholeBodyPlanRequest>(std::move(plan_request)), body,
          accepted);
      return;
  }
}

void get_jobs(Context& context, const Request&, const Responder& respond) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& job : context.jobs.list()) list.push_back(job_summary_json(job->view()));
  respond(Response::json({{"jobs", list},
                          {"workers", context.jobs.workers()},
                          {"queued", context.jobs.queued()},
                          {"queue_capacity", context.jobs.queue_capacity()}}));
}

void cancel_job(Context& context, const Request& request, const Responder& respond) {
  const auto job = find_job(context, request.params.at("id"));
  const auto state = job->state();
  if (jobs::finished(state)) {
    throw Error(ErrorCode::job_finished,
                "job " + job->id() + " has already " + std::string(to_string(state)));
  }
  job->request_cancel();
  auto response = Response::json(job_json(job->view()), 202);
  response.headers.emplace_back("Location", "/v1/jobs/" + job->id());
  respond(std::move(response));
}

planning::IkRequest ik_request(const api::IkRequestSpec& spec,
                               const planning::PlanningScenePtr& scene) {
  planning::IkRequest ik;
  ik.target = pose_in_root(spec.pose, *scene);
  ik.position_tolerance = spec.pose.position_tolerance;
  ik.orientation_tolerance = spec.pose.orientation_tolerance;
  ik.orientation = spec.pose.orientation_given;
  ik.max_solutions = spec.max_solutions;
  ik.hard_timeout = spec.timeout;
  ik.seed = spec.seed.value_or(1);
  if (spec.check_collisions) {
    auto options = collision_options(spec.collision.value_or(api::CollisionSpec{}));
    options.moving_variables = scene->robot->group(spec.group);
    auto checker = std::make_shared<planning::CollisionChecker>(scene, options);
    ik.accept = [checker](const planning::JointVector& q) { return checker->valid(q); };
  }
  return ik;
}

nlohmann::json ik_json(const planning::IkResult& result, const planning::PlanningScene& scene,
                       const std::vector<int>& vars) {
  nlohmann::json solutions = nlohmann::json::array();
  for (const auto& q : result.solutions) {
    nlohmann::json joints = nlohmann::json::object();
    for (int v : vars) joints[scene.robot->variables()[v].name] = q[v];
    solutions.push_back(joints);
  }
  return {{"solutions", solutions},
          {"position_error", result.position_error},
          {"orientation_error", result.orientation_error},
          {"attempts", result.attempts}};
}

void post_ik(Context& context, const Request& request, const Responder& respond) {
  const auto spec = api::parse_ik(json_body(request));
  const auto scene = context.motion.planning_scene();
  if (!scene->robot->groups().count(spec.group)) {
    throw Error(ErrorCode::unknown_group, "unknown group '" + spec.group + "'");
  }
  context.motion.post_checked(
      [scene, spec, respond] {
        const auto& vars = scene->robot->group(spec.group);
        const auto result =
            planning::solve_ik(*scene->robot, vars, scene->current, ik_request(spec, scene));
        if (result.solutions.empty()) {
          const bool collides = result.rejected > 0;
          respond(Response::error(
              collides
                  ? Error(ErrorCode::goal_in_collision, "the pose is reachable only in collision")
                  : Error(
                        ErrorCode::goal_unreachable,
                        "the pose is unreachable (" + planning::unreachable_reason(result) + ")")));
          return;
        }
        respond(Response::json(ik_json(result, *scene, vars)));
      },
      [respond](const Error& error) { respond(Response::error(error)); });
}

void post_collision_check(Context& context, const Request& request, const Responder& respond) {
  const auto spec = api::parse_collision_check(json_body(request));
  const auto scene = context.motion.planning_scene();
  std::vector<int> movable = scene->robot->group("arm");
  const auto& gripper = scene->robot->group("gripper");
  movable.insert(movable.end(), gripper.begin(), gripper.end());
  const auto q = with_joints(*scene, spec.joints, movable);
  auto options = collision_options(spec.collision);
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
  nlohmann::json out = {
      {"valid", valid},
      {"min_distance", std::isfinite(clearance.distance) ? clearance.distance : 1e9},
      {"contacts", contacts}};
  if (!clearance.first.empty()) out["closest"] = {{"a", clearance.first}, {"b", clearance.second}};
  respond(Response::json(out));
}

}  // namespace

void add_plan_routes(http::Router& router, Context& context) {
  router.add(Method::post, "/v1/plan", with_context(context, post_plan));
  router.add(Method::get, "/v1/jobs", with_context(context, get_jobs));
  router.add(Method::get, "/v1/jobs/{id}",
             [&context](const Request& request, const Responder& respond) {
               api::QueryReader query(request.query);
               const auto fields = query.string("fields");
               query.finish();
               const auto selection = fields ? parse_fields(*fields) : FieldSelection{};
               const auto job = job_json(find_job(context, request.params.at("id"))->view());
               respond(Response::json(select_fields(job, selection)));
             });
  router.add(Method::del, "/v1/jobs/{id}", with_context(context, cancel_job));
  router.add(Method::get, "/v1/planners", [](const Request&, const Responder& respond) {
    respond(Response::json({{"arm", planning::geometric_planner_names()},
                            {"base", planning::kinodynamic_planner_names()},
                            {"base_geometric", planning::geometric_planner_names()},
                            {"base_modes", {"control", "dubins", "reeds_shepp"}},
                            {"base_controllers", {"smooth", "waypoint"}}}));
  });
  router.add(Method::post, "/v1/ik", with_context(context, post_ik));
  router.add(Method::post, "/v1/collision/check", with_context(context, post_collision_check));
}

}  // namespace porthos::routes
