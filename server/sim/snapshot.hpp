#pragma once
// An immutable picture of the simulation at one step, published by the simulation thread for every
// reader (HTTP handlers, renderers, planners). Readers never touch the simulation's mjData.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/base_controller.hpp"
#include "model/scene.hpp"
#include "porthos/common/names.hpp"
#include "porthos/planning/diff_drive.hpp"
#include "sim/events.hpp"

namespace porthos::sim {

struct JointSnapshot {
  double position = 0.0;
  double velocity = 0.0;
  double effort = 0.0;     // actuator output (N*m or N)
  double target = 0.0;     // hold goal
  double reference = 0.0;  // setpoint tracked this step (moves toward the goal)
};

// A body's pose in the world (MuJoCo order: quaternion w x y z).
struct BodyPose {
  int body = -1;
  std::array<double, 3> position{};
  std::array<double, 4> quaternion{1, 0, 0, 0};
};

// A robot body touching something outside the robot (sim/robot_contacts.hpp).
struct RobotContact {
  std::string link;    // the robot's body
  std::string with;    // the body touched, or the world geom (floor, wall)
  double force = 0.0;  // N, normal, summed over the pair's contact points
};

struct StateSnapshot {
  model::ScenePtr scene;  // the model this state belongs to
  std::uint64_t step = 0;
  double sim_time = 0.0;
  double real_time_factor = 0.0;        // measured over the last second of wall time
  std::optional<double> requested_rtf;  // empty: as fast as possible
  bool paused = false;

  planning::Pose2D base_pose;  // ground truth
  double base_height = 0.0;
  planning::Twist2D base_twist;  // ground truth (forward speed, yaw rate)
  planning::Pose2D odometry;
  control::BaseCommandState base_command;
  double slip_factor_v = 1.0;
  double slip_factor_omega = 1.0;

  std::vector<JointSnapshot> joints;  // RobotLayout::joints() order
  std::array<double, 3> end_effector_position{};
  std::array<double, 4> end_effector_orientation{0, 0, 0, 1};  // x y z w
  double gripper_opening = 0.0;
  // The finger pads (claw_right's, claw_left's) and the grip (control/grip.hpp).
  struct Finger {
    std::string touching;       // body (or world geom) touched outside the robot; empty: none
    double normal_force = 0.0;  // N
    bool pressing = false;      // pressing with the grip force
  };
  std::array<Finger, 2> fingers;
  std::array<double, 3> tcp_position{};  // the tool centre point between the pads (world)
  std::array<double, 4> tcp_orientation{0, 0, 0, 1};  // x y z w, world (link7's axes)
  double grip_force = 3.0;                            // N per finger, of the last command
  bool gripper_closing = false;                       // the last command closes
  bool grasped = false;                               // both fingers press the same object
  int held_body = -1;                                 // the object grasped (body id), -1: none
  std::string holding;  // the object held: grasped, or attached to a link; empty: none
  std::vector<RobotContact> contacts;  // the robot against the world, strongest first

  ArmMode arm_mode = ArmMode::feedforward;
  HeadingSource odometry_heading = HeadingSource::gyro;
  bool slip_compensation = true;
  double watchdog_timeout = 0.5;
  int instability_resets = 0;     // divergences survived (restored or reset)
  std::uint64_t event_count = 0;  // events logged since the start
  EventList events;               // the latest of them (sim/events.hpp)

  // Poses of the world's bodies with collision geometry (Scene::world_bodies), for planning.
  std::vector<BodyPose> world_bodies;

  // The full physical state, for threads that rebuild their own mjData (rendering, planning).
  std::vector<double> qpos;
  std::vector<double> qvel;
};
using SnapshotPtr = std::shared_ptr<const StateSnapshot>;

}  // namespace porthos::sim
