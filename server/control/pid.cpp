#include "control/pid.hpp"

#include <algorithm>

namespace porthos::control {

Pid::Pid(PidGains gains, double output_limit, AntiWindup anti_windup)
    : gains_(gains), output_limit_(output_limit), anti_windup_(anti_windup) {}

double Pid::update(double error, double error_rate, double dt, double feedforward) {
  const double unsaturated_without_i = feedforward + gains_.p * error + gains_.d * error_rate;
  const double candidate =
      std::clamp(integral_term_ + gains_.i * error * dt, -gains_.i_clamp, gains_.i_clamp);
  if (anti_windup_ == AntiWindup::clamp) {
    integral_term_ = candidate;
  } else {
    // Integrate only while that does not push a saturated output further into saturation.
    const double output = unsaturated_without_i + candidate;
    const bool pushing_high = output > output_limit_ && candidate > integral_term_;
    const bool pushing_low = output < -output_limit_ && candidate < integral_term_;
    if (!pushing_high && !pushing_low) integral_term_ = candidate;
  }
  return std::clamp(unsaturated_without_i + integral_term_, -output_limit_, output_limit_);
}

}  // namespace porthos::control
