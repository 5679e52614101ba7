#pragma once
// What a pick or place task will do: its checked stages in order, built before anything moves
// (task_stages.cpp, task_runner.cpp) and run one by one (task_run.cpp).

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "porthos/planning/arm_planner.hpp"
#include "porthos/planning/diff_drive.hpp"

namespace porthos::tasks {

// The lab's numbers (ROBOT.md section 8): approach along the fingers 0.06 m (0.04 at least), lift
// straight up after grasping; after releasing, back off along the fingers (or rise).
struct TaskSettings {
  double approach = 0.06;           // m
  double min_approach = 0.04;       // m
  double lift = 0.05;               // m above the support after grasping, and before placing
  double retreat_up = 0.08;         // m up after releasing, where backing off cannot be planned
  double approach_padding = 0.001;  // m: the open pads pass the object a few mm away
  double gripper_timeout = 3.0;     // s of simulated time for the fingers to close or open
};

// What one stage does.
struct Stage {
  enum class Kind {
    note,   // reports what the checks before the start found (the base placement)
    open,   // the fingers, until fully open and holding nothing
    close,  // the fingers, until they grasp the task's object
    move,   // the arm to `joints`, planned in joint space
    line,   // the gripper along a straight line
    drive,  // the base to `drive_to`
  };
  Stage(std::string name, Kind kind) : name(std::move(name)), kind(kind) {}

  std::string name;
  Kind kind;
  std::vector<double> joints;    // move: the arm's goal (group order)
  planning::CartesianGoal line;  // line: its settings, and root-frame waypoints unless:
  // line: one waypoint this far from where the gripper is when the stage runs, in the root frame
  // (rise) or link7's (back off), so a shorter approach does not skew the lift that follows.
  std::optional<Eigen::Vector3d> rise;
  std::optional<Eigen::Vector3d> back_off;
  // line: when it cannot be planned, rise this far instead (unchecked: the open pads slide up
  // past the object they just let go of).
  std::optional<double> otherwise_rise;
  double padding = 0.01;      // m, known objects only (the OctoMap sees the object itself)
  planning::Pose2D drive_to;  // drive: the root link's goal in the world
  std::map<std::string, double> figures;  // note: its numbers
};

// Thrown out of a search the task's cancel (or the server's stop) interrupted.
struct TaskCanceled : std::runtime_error {
  TaskCanceled() : std::runtime_error("canceled") {}
};

struct TaskPlan {
  std::string kind;  // "pick", "place"
  std::string object;
  double force = 3.0;     // N per finger
  double timeout = 60.0;  // s of simulated time
  std::vector<Stage> stages;
  // After a drive: the arm's stages from where the base stopped (a centimetre or so from the
  // goal), checked again there; throws Error when there are none, and TaskCanceled once
  // `cancelled` says so (asked before each base pose it tries).
  std::function<std::vector<Stage>(const std::function<bool()>& cancelled)> after_drive;
  std::size_t stage_count = 0;              // all stages, after_drive's included
  std::optional<Eigen::Vector3d> place_at;  // place: where the object's centre should end, world
};

}  // namespace porthos::tasks
