#include "sim/simulation.hpp"

#include <cmath>

#include <spdlog/spdlog.h>

#include "porthos/common/error.hpp"
#include "sim/robot_contacts.hpp"

namespace porthos::sim {

namespace {

double gripper_opening(const mjData& data, const model::RobotLayout& robot) {
  return data.qpos[robot.joints()[robot.claw_right_index()].qpos_adr] -
         data.qpos[robot.joints()[robot.claw_left_index()].qpos_adr];
}

std::string name_of(const mjModel& model, const control::FingerContact& contact) {
  const char* name = contact.body == 0 ? mj_id2name(&model, mjOBJ_GEOM, contact.geom)
                                       : mj_id2name(&model, mjOBJ_BODY, contact.body);
  return name != nullptr ? name : "object";
}

}  // namespace

Simulation::Simulation(model::ScenePtr scene)
    : scene_(std::move(scene)),
      data_(model::make_data(*scene_->model)),
      arm_(scene_->robot),
      base_(scene_->robot),
      odometry_(scene_->robot) {
  reset();
}

std::unique_ptr<Simulation> Simulation::continuing(
    model::ScenePtr scene, const Simulation& previous,
    const std::map<std::string, std::vector<double>>& placed) {
  auto next = std::make_unique<Simulation>(std::move(scene));
  const mjModel& from = *previous.scene_->model;
  const mjModel& to = *next->scene_->model;
  const mjData& old = *previous.data_;
  mjData& data = *next->data_;
  for (int j = 0; j < to.njnt; ++j) {
    const char* name = mj_id2name(&to, mjOBJ_JOINT, j);
    if (name == nullptr) continue;
    const int qpos_size = to.jnt_type[j] == mjJNT_FREE ? 7 : to.jnt_type[j] == mjJNT_BALL ? 4 : 1;
    const int dof_size = to.jnt_type[j] == mjJNT_FREE ? 6 : to.jnt_type[j] == mjJNT_BALL ? 3 : 1;
    const int k = mj_name2id(&from, mjOBJ_JOINT, name);
    if (k >= 0 && from.jnt_type[k] == to.jnt_type[j]) {
      std::copy_n(old.qpos + from.jnt_qposadr[k], qpos_size, data.qpos + to.jnt_qposadr[j]);
      std::copy_n(old.qvel + from.jnt_dofadr[k], dof_size, data.qvel + to.jnt_dofadr[j]);
    } else if (auto it = placed.find(name);
               it != placed.end() && static_cast<int>(it->second.size()) == qpos_size) {
      std::copy(it->second.begin(), it->second.end(), data.qpos + to.jnt_qposadr[j]);
    }
  }
  data.time = old.time;
  next->steps_ = previous.steps_;
  next->instability_resets_ = previous.instability_resets_;
  next->events_ = previous.events_;
  mj_forward(&to, &data);
  next->guard_.reset(to, data);
  next->restart_controllers();
  next->odometry_.reset(data, previous.odometry_.pose());
  next->arm_.set_mode(previous.arm_.mode());
  for (std::size_t i = 0; i < previous.arm_.size(); ++i) {
    next->arm_.set_goal(i, previous.arm_.goal(i));
  }
  next->grip_.carry_over(previous.grip_);
  next->base_.set_slip_compensation(previous.base_.slip_compensation());
  next->base_.set_watchdog_timeout(previous.base_.watchdog_timeout());
  next->odometry_.set_heading_source(previous.odometry_.heading_source());
  return next;
}

void Simulation::restart_controllers() {
  arm_.reset(*data_);
  grip_.reset(arm_, scene_->robot);
  base_.reset();
  const double heading = control::base_heading(*data_, scene_->robot);
  const mjtNum* base = data_->qpos + scene_->robot.base_qpos_adr();
  odometry_.reset(*data_, {base[0], base[1], heading});
}

void Simulation::abort_executions(const std::string& reason) {
  if (base_execution_) {
    base_execution_->abort_now(reason);
    base_execution_.reset();
  }
  if (arm_execution_) {
    arm_execution_->abort(reason);
    arm_execution_.reset();
  }
}

void Simulation::reset(const std::optional<std::string>& keyframe) {
  abort_executions("the simulation was reset");
  const mjModel& model = *scene_->model;
  const int key = model::find_keyframe(model, keyframe.value_or("home"));
  if (key >= 0) {
    mj_resetDataKeyframe(&model, data_.get(), key);
  } else {
    mj_resetData(&model, data_.get());
  }
  mj_forward(&model, data_.get());
  guard_.reset(model, *data_);
  steps_ = 0;
  restart_controllers();
}

void Simulation::teleport(const std::optional<planning::Pose2D>& base,
                          const std::map<std::string, double>& joints) {
  const mjModel& model = *scene_->model;
  mjData& data = *data_;
  const auto& robot = scene_->robot;
  if (base && base_execution_) {
    base_execution_->abort_now("the base was teleported");
    base_execution_.reset();
  }
  if (base) {
    mjtNum* q = data.qpos + robot.base_qpos_adr();
    q[0] = base->x;
    q[1] = base->y;
    q[3] = std::cos(base->theta / 2.0);
    q[4] = 0.0;
    q[5] = 0.0;
    q[6] = std::sin(base->theta / 2.0);
  }
  for (const auto& [name, value] : joints) {
    if (const auto* joint = robot.find_joint(name)) data.qpos[joint->qpos_adr] = value;
  }
  mju_zero(data.qvel, model.nv);
  mj_forward(&model, &data);
  guard_.reset(model, data);
  restart_controllers();
}

void Simulation::step() {
  const mjModel& model = *scene_->model;
  mjData& data = *data_;
  const double time_before = data.time;
  mj_step1(&model, &data);
  if (arm_execution_ && !arm_execution_->update(model, arm_, data, scene_->robot)) {
    arm_execution_.reset();
  }
  grip_.update(control::finger_contacts(model, data, scene_->robot), data, arm_, scene_->robot);
  arm_.set_payload(grip_.grasped_body(model));
  arm_.update(model, data);
  if (base_execution_ && !base_execution_->update(model, data, scene_->robot, base_)) {
    base_execution_.reset();
  }
  base_.update(model, data);
  mj_step2(&model, &data);
  odometry_.update(data, model.opt.timestep);
  ++steps_;

  if (auto problem = guard_.check(model, data)) {
    recover(*problem, time_before);
  } else if (auto full = guard_.overflow(data)) {
    events_.add(data.time, "overflow", *full);
  }
}

void Simulation::recover(const std::string& problem, double time_before) {
  const mjModel& model = *scene_->model;
  mjData& data = *data_;
  ++instability_resets_;
  const double time = time_before + model.opt.timestep;
  const std::string what =
      "the simulation diverged at t = " + std::to_string(time_before) + " s (" + problem + ")";
  abort_executions(what);
  std::string outcome;
  if (guard_.restore(model, data, time)) {
    outcome = "; restored the state of t = " + std::to_string(guard_.saved_time()) + " s at rest";
  } else {
    // It diverged again soon after a restore (or there was no good state): start over, at rest.
    const int key = model::find_keyframe(model, "home");
    if (key >= 0) {
      mj_resetDataKeyframe(&model, &data, key);
    } else {
      mj_resetData(&model, &data);
    }
    mju_zero(data.qvel, model.nv);
    data.time = time;
    outcome = "; reset to the start state at rest";
  }
  mj_forward(&model, &data);
  guard_.reset(model, data);
  restart_controllers();
  spdlog::error("{}{}", what, outcome);
  events_.add(time, "diverged", what + outcome);
}

void Simulation::start_arm_execution(std::unique_ptr<execution::ArmExecution> execution) {
  if (arm_execution_) {
    throw Error(ErrorCode::arm_busy, "the arm is already executing a trajectory; cancel it first");
  }
  if (base_execution_) {  // its footprint was checked for the arm's posture at planning
    throw Error(ErrorCode::base_busy,
                "the base is executing a plan checked for the arm's present posture; wait for it "
                "or cancel it first");
  }
  arm_execution_ = std::move(execution);
}

bool Simulation::cancel_arm_execution(std::optional<execution::ExecutionId> which) {
  if (!arm_execution_ || (which && arm_execution_->id() != *which)) return false;
  arm_execution_->cancel();
  return true;
}

void Simulation::start_base_execution(std::unique_ptr<execution::BaseExecution> execution) {
  if (base_execution_) {
    throw Error(ErrorCode::base_busy, "the base is already executing a plan; cancel it first");
  }
  if (arm_execution_) {  // the plan's footprint assumes the arm keeps one posture
    throw Error(ErrorCode::arm_busy,
                "the arm is executing a trajectory, and a base plan is checked for one arm "
                "posture; wait for it or cancel it first");
  }
  base_execution_ = std::move(execution);
}

void Simulation::start_whole_body_execution(std::unique_ptr<execution::ArmExecution> arm,
                                            std::unique_ptr<execution::BaseExecution> base) {
  if (arm_execution_) {
    throw Error(ErrorCode::arm_busy, "the arm is already executing a trajectory; cancel it first");
  }
  if (base_execution_) {
    throw Error(ErrorCode::base_busy, "the base is already executing a plan; cancel it first");
  }
  arm_execution_ = std::move(arm);
  base_execution_ = std::move(base);
}

bool Simulation::cancel_base_execution(std::optional<execution::ExecutionId> which) {
  if (!base_execution_ || (which && base_execution_->id() != *which)) return false;
  base_execution_->cancel();
  return true;
}

bool Simulation::abort_base_execution(const std::string& reason,
                                      std::optional<execution::ExecutionId> which) {
  if (!base_execution_ || (which && base_execution_->id() != *which)) return false;
  base_execution_->abort(reason);
  return true;
}

void Simulation::apply(const BaseVelocityCommand& command) {
  if (base_execution_) {
    throw Error(ErrorCode::base_busy,
                "the base is executing a plan; cancel it before driving it by hand");
  }
  base_.command(command.twist, command.duration, data_->time);
}

void Simulation::apply(const ArmTargetsCommand& command) {
  if (arm_execution_) {
    throw Error(ErrorCode::arm_busy,
                "the arm is executing a trajectory; cancel it before new targets");
  }
  const double scale = command.velocity_scale.value_or(1.0);
  for (const auto& [name, position] : command.positions) {
    if (const auto index = scene_->robot.joint_index(name)) arm_.set_goal(*index, position, scale);
  }
}

void Simulation::apply(const GripperCommand& command) {
  const auto& robot = scene_->robot;
  const double opening = command.opening;
  grip_.command(opening, gripper_opening(*data_, robot), command.force);
  // The two fingers move symmetrically: claw_right opens positive, claw_left negative.
  arm_.set_goal(robot.claw_right_index(), opening / 2.0);
  arm_.set_goal(robot.claw_left_index(), -opening / 2.0);
}

void Simulation::apply(const ControlSettings& settings) {
  if (settings.arm_mode) arm_.set_mode(*settings.arm_mode);
  if (settings.slip_compensation) base_.set_slip_compensation(*settings.slip_compensation);
  if (settings.watchdog_timeout) base_.set_watchdog_timeout(*settings.watchdog_timeout);
  if (settings.odometry_heading) odometry_.set_heading_source(*settings.odometry_heading);
}

void Simulation::fill_gripper(const mjModel& model, const mjData& data,
                              StateSnapshot& snapshot) const {
  // Post-step contacts and the solver's forces of the step just taken.
  const auto contacts = control::finger_contacts(model, data, scene_->robot);
  for (std::size_t f = 0; f < 2; ++f) {
    auto& finger = snapshot.fingers[f];
    finger.touching = contacts[f].body >= 0 ? name_of(model, contacts[f]) : std::string();
    finger.normal_force = contacts[f].normal_force;
    finger.pressing = grip_.pressed_body(f) >= 0;
  }
  const int tcp = scene_->robot.tcp_site();
  for (int k = 0; k < 3; ++k) snapshot.tcp_position[k] = data.site_xpos[3 * tcp + k];
  mjtNum q[4];  // w x y z
  mju_mat2Quat(q, data.site_xmat + 9 * tcp);
  const double sign = q[0] < 0.0 ? -1.0 : 1.0;
  snapshot.tcp_orientation = {sign * q[1], sign * q[2], sign * q[3], sign * q[0]};
  snapshot.grip_force = grip_.force();
  snapshot.gripper_closing = grip_.closing();
  const int grasped = grip_.grasped_body(model);
  snapshot.grasped = grasped > 0;
  snapshot.held_body = grasped;
  snapshot.holding.clear();
  if (grasped > 0) {
    const char* name = mj_id2name(&model, mjOBJ_BODY, grasped);
    snapshot.holding = name != nullptr ? name : "object";
  } else if (!scene_->attached.empty()) {
    snapshot.holding = scene_->attached.front().name;  // welded by POST /v1/scene/attach
  }
}

void Simulation::fill_snapshot(StateSnapshot& snapshot) {
  const mjModel& model = *scene_->model;
  mjData& data = *data_;
  const auto& robot = scene_->robot;
  // Body poses of the post-step state (mj_step leaves them one step behind qpos).
  mj_kinematics(&model, &data);

  snapshot.scene = scene_;
  snapshot.step = steps_;
  snapshot.sim_time = data.time;
  const mjtNum* base = data.qpos + robot.base_qpos_adr();
  snapshot.base_pose = {base[0], base[1], control::base_heading(data, robot)};
  snapshot.base_height = base[2];
  snapshot.base_twist = control::base_twist(data, robot);
  snapshot.odometry = odometry_.pose();
  snapshot.base_command = base_.state();
  snapshot.slip_factor_v = base_.slip_factor_v();
  snapshot.slip_factor_omega = base_.slip_factor_omega();

  snapshot.joints.resize(robot.joints().size());
  for (std::size_t i = 0; i < robot.joints().size(); ++i) {
    const auto& joint = robot.joints()[i];
    snapshot.joints[i] = {data.qpos[joint.qpos_adr], data.qvel[joint.dof_adr], arm_.effort(i),
                          arm_.goal(i), arm_.reference(i).position};
  }
  const int ee = robot.end_effector_body();
  for (int k = 0; k < 3; ++k) snapshot.end_effector_position[k] = data.xpos[3 * ee + k];
  const mjtNum* q = data.xquat + 4 * ee;        // MuJoCo order w x y z
  const double sign = q[0] < 0.0 ? -1.0 : 1.0;  // report the w >= 0 half of the double cover
  snapshot.end_effector_orientation = {sign * q[1], sign * q[2], sign * q[3], sign * q[0]};
  snapshot.gripper_opening = gripper_opening(data, robot);
  fill_gripper(model, data, snapshot);
  snapshot.contacts = robot_contacts(model, data, robot, snapshot.held_body);

  snapshot.arm_mode = arm_.mode();
  snapshot.odometry_heading = odometry_.heading_source();
  snapshot.slip_compensation = base_.slip_compensation();
  snapshot.watchdog_timeout = base_.watchdog_timeout();
  snapshot.instability_resets = instability_resets_;
  snapshot.event_count = events_.count();
  snapshot.events = events_.list();
  snapshot.world_bodies.clear();
  for (int body : scene_->world_bodies) {
    BodyPose pose;
    pose.body = body;
    for (int k = 0; k < 3; ++k) pose.position[k] = data.xpos[3 * body + k];
    for (int k = 0; k < 4; ++k) pose.quaternion[k] = data.xquat[4 * body + k];
    snapshot.world_bodies.push_back(pose);
  }
  snapshot.qpos.assign(data.qpos, data.qpos + model.nq);
  snapshot.qvel.assign(data.qvel, data.qvel + model.nv);
}

}  // namespace porthos::sim
