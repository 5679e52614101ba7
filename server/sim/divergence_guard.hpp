#pragma once
// Numerical blow-up of a simulation: MuJoCo's bad-state warnings (it resets the data itself when
// positions, velocities or accelerations go bad) and any non-finite value, noticed within the
// step, with the last good state kept to go back to.
//
// Thread ownership: part of a Simulation, on its thread.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace porthos::sim {

class DivergenceGuard {
 public:
  // The state is good now (after a reset, a teleport, a rebuilt model).
  void reset(const mjModel& model, const mjData& data);
  // After a step: what went wrong, or nullopt. Remembers the state every few good steps.
  std::optional<std::string> check(const mjModel& model, const mjData& data);
  // Contact or constraint buffers that overflowed since the last call (a warning, not a reset).
  std::optional<std::string> overflow(const mjData& data);
  // Puts the last good positions back, at rest, at sim time `time`; false when there is none
  // or it was used less than a second of simulated time ago (then reset instead).
  bool restore(const mjModel& model, mjData& data, double time);
  double saved_time() const { return saved_time_; }

 private:
  static constexpr int kSaveEvery = 50;  // steps (0.1 s at 2 ms)
  void save(const mjModel& model, const mjData& data);

  int seen_[mjNWARNING] = {};
  std::vector<double> qpos_;
  std::vector<double> act_;
  double saved_time_ = -1.0;
  double last_restore_ = -1e9;
  int steps_since_save_ = 0;
};

}  // namespace porthos::sim
