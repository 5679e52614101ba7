#pragma once
// A PID on position error with the derivative on velocity error (no derivative kick), an integral
// clamp (ROS control_toolbox's i_clamp: |I term| <= i_clamp) and a saturated output.

#include <limits>

namespace porthos::control {

struct PidGains {
  double p = 0.0;
  double i = 0.0;
  double d = 0.0;
  // Bound on the integral term's contribution; infinity means none (thesis: shoulder_base).
  double i_clamp = std::numeric_limits<double>::infinity();
};

class Pid {
 public:
  enum class AntiWindup {
    clamp,              // integral term kept within +/- i_clamp (the thesis's controllers)
    clamp_conditional,  // and no integration while the output saturates in the error's direction
  };

  Pid() = default;
  Pid(PidGains gains, double output_limit, AntiWindup anti_windup);

  // error = reference - measured; error_rate = reference velocity - measured velocity.
  // `feedforward` is added before saturation. Returns the saturated output.
  double update(double error, double error_rate, double dt, double feedforward = 0.0);
  void reset() { integral_term_ = 0.0; }

  double integral_term() const { return integral_term_; }
  const PidGains& gains() const { return gains_; }

 private:
  PidGains gains_;
  double output_limit_ = std::numeric_limits<double>::infinity();
  AntiWindup anti_windup_ = AntiWindup::clamp;
  double integral_term_ = 0.0;
};

}  // namespace porthos::control
