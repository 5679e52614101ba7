#include <gtest/gtest.h>

#include "control/pid.hpp"

using porthos::control::Pid;
using porthos::control::PidGains;

TEST(Pid, ProportionalDerivativeAndFeedforward) {
  Pid pid({2.0, 0.0, 0.5, 10.0}, 100.0, Pid::AntiWindup::clamp);
  EXPECT_DOUBLE_EQ(pid.update(1.0, 2.0, 0.01, 3.0), 2.0 + 1.0 + 3.0);
}

TEST(Pid, IntegralTermIsClampedAtIClamp) {
  Pid pid({0.0, 5.0, 0.0, 1.5}, 100.0, Pid::AntiWindup::clamp);
  double out = 0.0;
  for (int i = 0; i < 1000; ++i) out = pid.update(1.0, 0.0, 0.01);
  EXPECT_DOUBLE_EQ(pid.integral_term(), 1.5);
  EXPECT_DOUBLE_EQ(out, 1.5);
  // Because the state itself is clamped, a reversed error unwinds it at once (anti-windup).
  pid.update(-1.0, 0.0, 0.01);
  EXPECT_NEAR(pid.integral_term(), 1.5 - 0.05, 1e-12);
}

TEST(Pid, OutputSaturatesAtLimit) {
  Pid pid({100.0, 0.0, 0.0}, 2.42, Pid::AntiWindup::clamp);
  EXPECT_DOUBLE_EQ(pid.update(1.0, 0.0, 0.01), 2.42);
  EXPECT_DOUBLE_EQ(pid.update(-1.0, 0.0, 0.01), -2.42);
}

TEST(Pid, ConditionalIntegrationStopsWindupWhileSaturated) {
  Pid conditional({10.0, 5.0, 0.0, 100.0}, 1.0, Pid::AntiWindup::clamp_conditional);
  Pid plain({10.0, 5.0, 0.0, 100.0}, 1.0, Pid::AntiWindup::clamp);
  for (int i = 0; i < 500; ++i) {
    conditional.update(1.0, 0.0, 0.01);
    plain.update(1.0, 0.0, 0.01);
  }
  EXPECT_DOUBLE_EQ(conditional.integral_term(), 0.0);  // saturated from the first step
  EXPECT_NEAR(plain.integral_term(), 25.0, 1e-9);
  // Recovery: once the error reverses the conditional PID leaves saturation immediately.
  EXPECT_LT(conditional.update(-0.05, 0.0, 0.01), 0.0);
  EXPECT_GT(plain.update(-0.05, 0.0, 0.01), 0.0);
}

TEST(Pid, ResetClearsIntegrator) {
  Pid pid({0.0, 1.0, 0.0, 10.0}, 100.0, Pid::AntiWindup::clamp);
  pid.update(1.0, 0.0, 1.0);
  pid.reset();
  EXPECT_DOUBLE_EQ(pid.integral_term(), 0.0);
}
