#include "porthos/api/requests.hpp"
#include "routes/routes.hpp"
#include "sim/command_checks.hpp"

namespace porthos::routes {

using http::Method;
using http::Request;
using http::Responder;

namespace {

sim::BaseVelocityCommand base_command(const api::BaseVelocityRequest& request) {
  return {{request.v, request.omega}, request.duration};
}

sim::GripperCommand gripper_command(const api::GripperRequest& request,
                                    const model::RobotLayout& robot) {
  sim::GripperCommand command;
  command.force = request.force.value_or(command.force);
  switch (request.kind) {
    case api::GripperRequest::Kind::open:
      command.opening = robot.max_gripper_opening();
      break;
    case api::GripperRequest::Kind::close:
      command.opening = 0.0;
      break;
    case api::GripperRequest::Kind::opening:
      command.opening = request.opening;
      break;
  }
  return command;
}

struct BaseReply {
  planning::Twist2D twist;
  control::BaseCommandState state;
};

}  // namespace

void add_command_routes(http::Router& router, Context& context) {
  router.add(Method::post, "/v1/base/velocity",
             [&context](const Request& request, const Responder& respond) {
               const auto command = base_command(api::parse_base_velocity(json_body(request)));
               sim::check_command(*context.sim.scene(), command);
               context.sim.call(
                   [command](sim::Simulation& simulation) {
                     simulation.apply(command);
                     return BaseReply{command.twist, simulation.base().state()};
                   },
                   respond_with<BaseReply>(respond, [](const BaseReply& r) {
                     return nlohmann::json{{"v", r.twist.v},
                                           {"omega", r.twist.omega},
                                           {"has_duration", r.state.has_duration},
                                           {"expires_at", r.state.expires_at}};
                   }));
             });

  router.add(Method::post, "/v1/arm/joints",
             [&context](const Request& request, const Responder& respond) {
               const auto parsed = api::parse_arm_joints(json_body(request));
               const sim::ArmTargetsCommand command{parsed.positions, parsed.velocity_scale};
               sim::check_command(*context.sim.scene(), command);
               context.sim.call(
                   [command](sim::Simulation& simulation) {
                     simulation.apply(command);
                     return Done{};
                   },
                   respond_with<Done>(respond, [command](const Done&) {
                     return nlohmann::json{{"targets", command.positions}};
                   }));
             });

  router.add(
      Method::post, "/v1/gripper", [&context](const Request& request, const Responder& respond) {
        const auto scene = context.sim.scene();
        const auto command = gripper_command(api::parse_gripper(json_body(request)), scene->robot);
        sim::check_command(*scene, command);
        context.sim.call(
            [command](sim::Simulation& simulation) {
              simulation.apply(command);
              const auto& robot = simulation.scene().robot;
              return simulation.arm().goal(robot.claw_right_index()) -
                     simulation.arm().goal(robot.claw_left_index());
            },
            respond_with<double>(respond, [](double opening) {
              return nlohmann::json{{"target_opening", opening}};
            }));
      });
}

}  // namespace porthos::routes
