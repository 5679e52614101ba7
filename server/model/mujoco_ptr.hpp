#pragma once
// Owning handles for MuJoCo's C objects. The compiled mjModel is immutable once loaded and shared
// between threads as ModelPtr; every mjData has exactly one owning thread (see its holder).

#include <memory>

#include <mujoco/mujoco.h>

namespace porthos::model {

struct MjDataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
using DataPtr = std::unique_ptr<mjData, MjDataDeleter>;

using ModelPtr = std::shared_ptr<const mjModel>;

// Takes ownership of a model returned by mj_loadXML / mj_copyModel.
ModelPtr adopt_model(mjModel* model);

// A fresh mjData for `model`, owned by the caller's thread.
DataPtr make_data(const mjModel& model);

// Routes MuJoCo's warnings to the log and turns its errors into exceptions (instead of exit()).
void install_mujoco_handlers();

}  // namespace porthos::model
