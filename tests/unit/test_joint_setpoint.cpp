#include <gtest/gtest.h>

#include <cmath>

#include "control/joint_setpoint.hpp"

using porthos::control::JointReference;
using porthos::control::JointSetpoint;

TEST(JointSetpoint, ReachesGoalWithinVelocityAndAccelerationLimits) {
  JointSetpoint setpoint;
  setpoint.reset(0.0);
  setpoint.set_goal(1.2, 2.0, 4.0);
  const double dt = 0.002;
  double previous_v = 0.0;
  double max_v = 0.0;
  int steps = 0;
  while (!setpoint.at_goal() && steps < 10000) {
    const auto& ref = setpoint.advance(dt);
    max_v = std::max(max_v, std::abs(ref.velocity));
    EXPECT_LE(std::abs(ref.velocity - previous_v), 4.0 * dt + 1e-9);
    previous_v = ref.velocity;
    ++steps;
  }
  EXPECT_TRUE(setpoint.at_goal());
  EXPECT_DOUBLE_EQ(setpoint.reference().position, 1.2);
  EXPECT_LE(max_v, 2.0 + 1e-12);
  EXPECT_GT(max_v, 1.9);  // actually uses the allowed speed
  // Time-optimal trapezoid: 1.2 rad at 2 rad/s with 4 rad/s^2 takes 1.1 s.
  EXPECT_NEAR(steps * dt, 1.1, 0.02);
}

TEST(JointSetpoint, ShortMoveIsTriangular) {
  JointSetpoint setpoint;
  setpoint.reset(0.5);
  setpoint.set_goal(0.4, 5.0, 4.0);
  double min_v = 0.0;
  for (int i = 0; i < 1000 && !setpoint.at_goal(); ++i) {
    min_v = std::min(min_v, setpoint.advance(0.002).velocity);
  }
  EXPECT_TRUE(setpoint.at_goal());
  EXPECT_NEAR(min_v, -std::sqrt(4.0 * 0.1), 0.02);  // peak speed sqrt(a * d)
}

TEST(JointSetpoint, ExternalReferenceIsPassedThrough) {
  JointSetpoint setpoint;
  setpoint.reset(0.0);
  setpoint.set_reference({0.3, 0.1, 0.2});
  const auto& ref = setpoint.advance(0.002);
  EXPECT_DOUBLE_EQ(ref.position, 0.3);
  EXPECT_DOUBLE_EQ(ref.velocity, 0.1);
  EXPECT_DOUBLE_EQ(setpoint.goal(), 0.3);
}
