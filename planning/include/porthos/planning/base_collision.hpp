#pragma once
// Collision checking of the robot standing at an SE(2) pose: the whole robot (chassis, wheels,
// tower, Kinect, the arm in its current posture and what the gripper holds), moved rigidly to
// (x, y, theta), against the world's known objects (the floor excepted) and, optionally, the
// OctoMap projected to the floor: any occupied voxel above `floor_clearance` blocks its whole
// column up to the robot's height, so obstacles the Kinect saw only in part still block the base.
// The robot's true 3D shapes are checked, so an arm held over a table is no collision while the
// base keeps off the table's legs-to-top volume.
//
// Thread ownership: like CollisionChecker, one per thread, built from an immutable scene.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "porthos/planning/diff_drive.hpp"
#include "porthos/planning/planning_scene.hpp"

namespace porthos::planning {

struct Bounds2D {
  double x_low = 0.0, x_high = 0.0, y_low = 0.0, y_high = 0.0;
};

struct BaseCollisionOptions {
  bool objects = true;
  bool octomap = false;
  double padding = 0.02;          // m around the robot's shapes
  double floor_clearance = 0.05;  // m: OctoMap voxels lower than this are floor
  // Links moved by these variables (and what they hold) are left out: whole-body planning checks
  // the arm, which moves, with its own CollisionChecker.
  std::vector<int> without_variables;
};

// Where the robot stands at its current pose (x, y, yaw of the root link in the world).
Pose2D base_pose_2d(const PlanningScene& scene);

class BaseCollisionChecker {
 public:
  BaseCollisionChecker(PlanningScenePtr scene, BaseCollisionOptions options);
  ~BaseCollisionChecker();
  BaseCollisionChecker(const BaseCollisionChecker&) = delete;
  BaseCollisionChecker& operator=(const BaseCollisionChecker&) = delete;

  bool valid(const Pose2D& pose);
  // What the robot at `pose` touches ("object:cylinder", "octomap"), empty when valid.
  std::vector<std::string> contacts(const Pose2D& pose);
  // The robot's extent around its root: the radius of the smallest circle about the root's
  // origin holding every (padded) shape, projected to the floor.
  double footprint_radius() const;
  std::size_t checks() const;
  // The box around the scene's known objects in the plane (the floor excepted); nullopt when
  // there are none.
  std::optional<Bounds2D> world_extent() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace porthos::planning
