#pragma once
// Differential-drive (unicycle) kinematics of the P3-AT as the thesis writes it (eq. 2.35-2.38):
//   v = r (phi_R + phi_L) / 2,  omega = r (phi_R - phi_L) / l,
//   x' = v cos(theta), y' = v sin(theta), theta' = omega.

namespace porthos::planning {

struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

struct Twist2D {
  double v = 0.0;      // m/s along the heading
  double omega = 0.0;  // rad/s, counter-clockwise
};

struct WheelSpeeds {
  double left = 0.0;   // rad/s
  double right = 0.0;  // rad/s
};

struct DriveGeometry {
  double wheel_radius = 0.111;     // m
  double wheel_separation = 0.40;  // m, l of the unicycle model
};

WheelSpeeds wheel_speeds_for(const DriveGeometry& drive, const Twist2D& twist);
Twist2D twist_from_wheels(const DriveGeometry& drive, const WheelSpeeds& wheels);

// Exact integration of a constant twist over dt (a circular arc; a line when omega = 0).
Pose2D integrate_twist(const Pose2D& pose, const Twist2D& twist, double dt);

// Angle wrapped to (-pi, pi].
double wrap_angle(double angle);

}  // namespace porthos::planning
