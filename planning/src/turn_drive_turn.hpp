#pragma once
// The base's steering in whole-body planning: turn in place, drive straight, turn in place. A
// skid-steer drive follows it exactly. Of driving forwards or backwards, the one turning less.

#include "porthos/planning/diff_drive.hpp"

namespace porthos::planning {

struct TurnDriveTurn {
  double first_turn = 0.0;   // rad, counter-clockwise positive
  double drive = 0.0;        // m along the heading after the first turn; negative: backwards
  double second_turn = 0.0;  // rad

  // Metres driven plus turn_weight x radians turned.
  double length(double turn_weight) const;
  // The pose a `fraction` in [0, 1] of the way along (by length) from `from`.
  Pose2D at(const Pose2D& from, double fraction, double turn_weight) const;
};

TurnDriveTurn turn_drive_turn(const Pose2D& from, const Pose2D& to);

}  // namespace porthos::planning
