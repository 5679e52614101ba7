#pragma once
// The reference a joint's PID tracks. Either it moves toward a hold goal on a time-optimal
// trapezoidal profile (velocity and acceleration limited, so a far target never asks more than the
// joint can do), or it is driven sample by sample from outside (trajectory execution).

namespace porthos::control {

struct JointReference {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
};

class JointSetpoint {
 public:
  // At rest at `position`, with that position as goal.
  void reset(double position);
  void set_goal(double goal, double max_velocity, double max_acceleration);
  // Externally driven reference for this step; the goal follows it.
  void set_reference(const JointReference& reference);

  // Advances one step toward the goal (no-op when externally driven) and returns the reference.
  const JointReference& advance(double dt);

  double goal() const { return goal_; }
  const JointReference& reference() const { return reference_; }
  bool at_goal() const { return reference_.position == goal_ && reference_.velocity == 0.0; }

 private:
  JointReference reference_;
  double goal_ = 0.0;
  double max_velocity_ = 1.0;
  double max_acceleration_ = 1.0;
  bool external_ = false;
};

}  // namespace porthos::control
