#include "sim/divergence_guard.hpp"

#include <algorithm>
#include <cmath>

namespace porthos::sim {

namespace {

bool finite(const mjtNum* values, int n) {
  return std::all_of(values, values + n, [](mjtNum x) { return std::isfinite(x); });
}

}  // namespace

void DivergenceGuard::reset(const mjModel& model, const mjData& data) {
  for (int w = 0; w < mjNWARNING; ++w) seen_[w] = data.warning[w].number;
  save(model, data);
}

void DivergenceGuard::save(const mjModel& model, const mjData& data) {
  qpos_.assign(data.qpos, data.qpos + model.nq);
  act_.assign(data.act, data.act + model.na);
  saved_time_ = data.time;
  steps_since_save_ = 0;
}

std::optional<std::string> DivergenceGuard::check(const mjModel& model, const mjData& data) {
  std::string problem;
  const std::pair<int, const char*> bad[] = {{mjWARN_BADQPOS, "positions"},
                                             {mjWARN_BADQVEL, "velocities"},
                                             {mjWARN_BADQACC, "accelerations"}};
  for (const auto& [warning, what] : bad) {
    if (data.warning[warning].number != seen_[warning]) {
      problem += std::string(problem.empty() ? "" : ", ") + "bad " + what;
      seen_[warning] = data.warning[warning].number;
    }
  }
  if (problem.empty() && (!finite(data.qpos, model.nq) || !finite(data.qvel, model.nv) ||
                          !finite(data.qacc, model.nv))) {
    problem = "non-finite state";
  }
  if (!problem.empty()) return "MuJoCo reported " + problem;
  if (++steps_since_save_ >= kSaveEvery) save(model, data);
  return std::nullopt;
}

std::optional<std::string> DivergenceGuard::overflow(const mjData& data) {
  std::string out;
  const std::pair<int, const char*> full[] = {{mjWARN_CONTACTFULL, "contacts"},
                                              {mjWARN_CNSTRFULL, "constraints"}};
  for (const auto& [warning, what] : full) {
    if (data.warning[warning].number != seen_[warning]) {
      out += std::string(out.empty() ? "" : ", ") + "too many " + what + " for MuJoCo's buffer";
      seen_[warning] = data.warning[warning].number;
    }
  }
  if (out.empty()) return std::nullopt;
  return out;
}

bool DivergenceGuard::restore(const mjModel& model, mjData& data, double time) {
  if (saved_time_ < 0.0 || time - last_restore_ < 1.0) return false;
  std::copy(qpos_.begin(), qpos_.end(), data.qpos);
  std::copy(act_.begin(), act_.end(), data.act);
  mju_zero(data.qvel, model.nv);
  mju_zero(data.qacc_warmstart, model.nv);
  data.time = time;
  last_restore_ = time;
  return true;
}

}  // namespace porthos::sim
