#include "model/mujoco_ptr.hpp"

#include <stdexcept>
#include <string>

#include <spdlog/spdlog.h>

namespace porthos::model {

ModelPtr adopt_model(mjModel* model) {
  return ModelPtr(model, [](const mjModel* m) { mj_deleteModel(const_cast<mjModel*>(m)); });
}

DataPtr make_data(const mjModel& model) {
  mjData* data = mj_makeData(&model);
  if (data == nullptr) throw std::runtime_error("mj_makeData failed");
  return DataPtr(data);
}

namespace {

void log_warning(const char* message) { spdlog::warn("mujoco: {}", message); }

[[noreturn]] void raise_error(const char* message) {
  throw std::runtime_error(std::string("mujoco error: ") + message);
}

}  // namespace

void install_mujoco_handlers() {
  mju_user_warning = log_warning;
  mju_user_error = raise_error;
}

}  // namespace porthos::model
