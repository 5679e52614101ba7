#pragma once
// The Kinect model in force, shared by the render route and the OctoMap service (thread-safe),
// and the frame counter that keys its noise.

#include <atomic>
#include <mutex>

#include "render/kinect_model.hpp"

namespace porthos::perception {

class KinectSettings {
 public:
  render::KinectModel get() const {
    std::lock_guard lock(mutex_);
    return model_;
  }
  void set(const render::KinectModel& model) {
    std::lock_guard lock(mutex_);
    model_ = model;
  }
  // A fresh index for each simulated Kinect frame.
  std::uint64_t next_frame() { return frames_.fetch_add(1); }

 private:
  mutable std::mutex mutex_;
  render::KinectModel model_;
  std::atomic<std::uint64_t> frames_{0};
};

}  // namespace porthos::perception
