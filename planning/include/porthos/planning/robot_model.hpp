#pragma once
// The robot as the planners see it: a kinematic tree of links (rooted at base_link), its movable
// joints (variables) with position, velocity, acceleration and effort limits, each link's collision
// shapes as primitives, and named groups ("arm", "gripper"). Built from the compiled MuJoCo model
// (robot_model_mujoco.hpp) or from URDF (urdf.hpp); immutable and shared between threads.

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

namespace porthos::planning {

using Isometry = Eigen::Isometry3d;

struct Shape {
  enum class Type { box, cylinder, capsule, sphere, plane };
  Type type = Type::box;
  // box: half extents; cylinder and capsule: (radius, half-length along z, 0); sphere: (radius);
  // plane: the half-space z <= 0 of its frame (world floors only).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Isometry origin = Isometry::Identity();  // in the link frame
  std::string name;
};

enum class JointType { fixed, revolute, continuous, prismatic };

struct Inertial {
  double mass = 0.0;
  Isometry origin = Isometry::Identity();               // centre of mass and principal axes
  Eigen::Vector3d principal = Eigen::Vector3d::Zero();  // principal moments
};

struct Link {
  std::string name;
  int parent = -1;         // link index, -1 for the root
  std::string joint_name;  // the joint connecting it to its parent
  JointType joint_type = JointType::fixed;
  Isometry origin = Isometry::Identity();  // parent link frame -> this link's frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // joint axis in this link's frame
  int variable = -1;                                // index of its variable, -1 when fixed
  std::vector<Shape> shapes;
  Inertial inertial;
};

struct Limits {
  double lower = 0.0;
  double upper = 0.0;
  double velocity = 1.0;
  double acceleration = 1.0;
  double effort = 0.0;
  bool bounded = true;  // false for continuous joints
};

struct Variable {
  std::string name;  // the joint's name
  int link = -1;     // the link it moves
  Limits limits;
};

class RobotModel {
 public:
  RobotModel(std::string name, std::vector<Link> links, std::vector<Variable> variables,
             std::map<std::string, std::vector<int>> groups, const std::string& end_effector);

  const std::string& name() const { return name_; }
  // Parents always come before their children.
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Variable>& variables() const { return variables_; }
  const std::map<std::string, std::vector<int>>& groups() const { return groups_; }

  int link_index(std::string_view name) const;                 // -1 when unknown
  int variable_index(std::string_view name) const;             // -1 when unknown
  const std::vector<int>& group(std::string_view name) const;  // throws when unknown
  int end_effector() const { return end_effector_; }

  // All variables at 0 (clamped into their limits).
  std::vector<double> default_positions() const;
  // True when every link in `links` is moved by a variable of `variables` (directly or through an
  // ancestor).
  std::vector<bool> links_moved_by(const std::vector<int>& variables) const;

 private:
  std::string name_;
  std::vector<Link> links_;
  std::vector<Variable> variables_;
  std::map<std::string, std::vector<int>> groups_;
  int end_effector_ = -1;
};

}  // namespace porthos::planning
