#pragma once
// The arm's stages of a pick or place from where the base stands in a planning scene, each
// checked before it is returned (IK with collision checks, the straight lines followable), and
// the posture the arm carries in while the base drives. Blocking (IK): off the I/O threads.

#include <optional>
#include <string>
#include <vector>

#include "model/scene.hpp"
#include "porthos/planning/grasps.hpp"
#include "porthos/planning/planning_scene.hpp"
#include "tasks/task_plan.hpp"

namespace porthos::tasks {

// Why a search found nothing: how many candidates failed how.
struct StageSearch {
  int tried = 0;
  int out_of_reach = 0;
  int in_collision = 0;
  std::string summary() const;  // "16 tried: 12 out of reach, 4 in collision"
};

// The gripper's geometry from the model: the tool centre point in link7, the jaw's opening.
planning::GripperGeometry gripper_geometry(const model::Scene& scene);

// The grasp whose tool centre point is at `tcp` (world), the fingers along its y axis.
planning::Grasp grasp_at(const planning::Isometry& tcp, const planning::GripperGeometry& gripper);

// Arm joints (group order) IK starts from instead of the current posture: where the same stages
// were found from a base pose a centimetre away (the placement the base drove to).
using IkHint = std::optional<std::vector<double>>;

// open, pre-grasp, approach, close, lift: the most direct grasp of `object` (or the `given` one)
// whose pre-grasp and grasp have collision-free IK solutions and whose approach can be followed.
std::optional<std::vector<Stage>> pick_stages(const planning::PlanningScenePtr& scene,
                                              const planning::WorldObject& object,
                                              const planning::GripperGeometry& gripper,
                                              const std::optional<planning::Grasp>& given,
                                              const TaskSettings& settings, StageSearch& search,
                                              const IkHint& hint = std::nullopt);

// transport, lower, release, retreat: `held` upright with its centre at `target` (world).
std::optional<std::vector<Stage>> place_stages(const planning::PlanningScenePtr& scene,
                                               const planning::AttachedObject& held,
                                               const Eigen::Vector3d& target,
                                               const TaskSettings& settings, StageSearch& search,
                                               const IkHint& hint = std::nullopt);

// The arm's joints (group order) to drive with: the home posture with an empty hand; holding
// something, the object pulled in over the base at the height it is at, upright.
std::optional<std::vector<double>> carry_posture(const planning::PlanningScenePtr& scene,
                                                 const planning::AttachedObject* held);

// The same scene with the arm at `arm` (group order).
planning::PlanningScenePtr with_arm_at(const planning::PlanningScene& scene,
                                       const std::vector<double>& arm);

// The box top the object's bottom would rest on at `position` (its centre), if any; `near`
// names the one under it, when the height is wrong.
bool on_a_surface(const planning::PlanningScene& scene, const std::string& held,
                  const Eigen::Vector3d& position, double half_height, std::string& near);

std::string metres(double value);  // "0.123 m"

// `pose` moved by `by`, in the frame `pose` is given in.
planning::Isometry translated(const planning::Isometry& pose, const Eigen::Vector3d& by);

}  // namespace porthos::tasks
