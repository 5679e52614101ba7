#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "porthos/planning/diff_drive.hpp"

using namespace porthos::planning;

TEST(DiffDrive, ThesisKinematicsRoundTrip) {
  const DriveGeometry drive{0.111, 0.40};
  const Twist2D twist{0.5, 0.8};
  const auto wheels = wheel_speeds_for(drive, twist);
  // omega = r (phi_R - phi_L) / l, v = r (phi_R + phi_L) / 2
  EXPECT_NEAR(drive.wheel_radius * (wheels.right - wheels.left) / drive.wheel_separation, 0.8,
              1e-12);
  EXPECT_NEAR(drive.wheel_radius * (wheels.right + wheels.left) / 2.0, 0.5, 1e-12);
  const auto back = twist_from_wheels(drive, wheels);
  EXPECT_NEAR(back.v, 0.5, 1e-12);
  EXPECT_NEAR(back.omega, 0.8, 1e-12);
}

TEST(DiffDrive, TurnInPlaceSpinsWheelsOppositely) {
  const auto wheels = wheel_speeds_for({0.111, 0.40}, {0.0, 1.0});
  EXPECT_NEAR(wheels.left, -wheels.right, 1e-12);
  EXPECT_NEAR(wheels.right, 0.2 / 0.111, 1e-12);
}

TEST(DiffDrive, IntegrateArcMatchesGeometry) {
  // A quarter circle of radius 1 m: v = 1, omega = 1, t = pi/2.
  const Pose2D end = integrate_twist({0, 0, 0}, {1.0, 1.0}, std::numbers::pi / 2);
  EXPECT_NEAR(end.x, 1.0, 1e-12);
  EXPECT_NEAR(end.y, 1.0, 1e-12);
  EXPECT_NEAR(end.theta, std::numbers::pi / 2, 1e-12);
  const Pose2D line = integrate_twist({1, 2, std::numbers::pi / 2}, {2.0, 0.0}, 0.5);
  EXPECT_NEAR(line.x, 1.0, 1e-12);
  EXPECT_NEAR(line.y, 3.0, 1e-12);
}

TEST(DiffDrive, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3 * std::numbers::pi / 2), -std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(7.0), 7.0 - 2 * std::numbers::pi, 1e-12);
}
