#pragma once
// Collision checking of robot configurations with FCL: self-collision (minus the allowed pairs),
// the robot against the known objects and the OctoMap (as an fcl::OcTree), objects the robot holds
// included. Broad-phase: a dynamic AABB tree over the world, AABB pre-tests for self pairs.
//
// Thread ownership: a CollisionChecker holds FCL objects whose transforms change with every
// query; each thread builds its own from a shared, immutable PlanningScene.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "porthos/planning/planning_scene.hpp"

namespace porthos::planning {

struct CollisionOptions {
  bool objects = true;  // check the known objects
  bool octomap = true;  // check the OctoMap
  bool self = true;     // check self-collision
  // m added around the robot's shapes, and those of what it holds, when checked against the world
  // (not between its own links, which touch by design).
  double padding = 0.0;
  // Only links moved by these variables (and what they hold) are checked against the world and
  // each other; empty: every link.
  std::vector<int> moving_variables;
  // Boxes around the shapes prove parts apart before FCL is asked, and prove room for the swept
  // check's leaps (free_travel); false: FCL alone for every answer, no leaps (the reference the
  // benchmarks compare with; the same answers from valid(), slower).
  bool box_proofs = true;
};

struct Contact {
  std::string first;  // "link7", "object:can", "octomap", "attached:cup"
  std::string second;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world
  double depth = 0.0;
};

struct Clearance {
  double distance = 0.0;  // m; negative or 0 when in collision
  std::string first;
  std::string second;
};

class CollisionChecker {
 public:
  CollisionChecker(PlanningScenePtr scene, CollisionOptions options);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  // True when configuration q (a full RobotModel vector) collides with nothing checked.
  bool valid(const JointVector& q);
  // How far a motion through q may go on either side of it with the checked parts' shapes
  // keeping the padding from the world (their padded boxes hold each shape grown by the padding
  // all round, and the shapes move no faster than `rates`) and the parts that may not touch
  // apart, proved with boxes around the shapes. `rates`, per robot variable: m that any point
  // downstream of that joint moves per unit of the motion's parameter (see TravelBound; 0 for
  // joints that stay put); the answer is in that unit, a lower bound, at most `cap`; 0 when the
  // boxes prove nothing (q may still be valid). Counted as a check.
  double free_travel(const JointVector& q, const std::vector<double>& rates, double cap);
  // The contacts of q (up to max_contacts), empty when valid.
  std::vector<Contact> contacts(const JointVector& q, int max_contacts = 16);
  // The smallest distance between a checked robot part and anything it is checked against.
  Clearance clearance(const JointVector& q);
  // The same to the world only (objects, OctoMap), without the robot's own pairs; infinite when
  // there is nothing. Not clamped at 0 by a collision.
  Clearance world_clearance(const JointVector& q);
  // Pairs of the robot's links (of those self-collision checks) closer than twice the padding in
  // q (their padded shapes overlap); only the pairs of links `wanted` accepts, when given.
  std::vector<std::pair<int, int>> self_near(
      const JointVector& q, const std::function<bool(int link_a, int link_b)>& wanted = {});

  // Moves the robot's root to `base` (world) for the queries that follow: the scene's base pose
  // until then. Whole-body planning moves the base with every state.
  void set_base_pose(const Isometry& base);

  const PlanningScene& scene() const;
  std::size_t checks() const;  // number of valid() calls so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace porthos::planning
