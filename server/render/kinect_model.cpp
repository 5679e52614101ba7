#include "render/kinect_model.hpp"

#include <cmath>
#include <random>

namespace porthos::render {

void KinectModel::apply(std::vector<float>& depth, std::uint64_t frame_index) const {
  if (!enabled) return;
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + frame_index);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  const double sigma_disparity = noise_coefficient * focal_baseline;  // px
  for (float& z : depth) {
    if (!(z >= min_range && z <= max_range)) {
      z = 0.0f;
      continue;
    }
    double disparity = focal_baseline / z;
    if (noise) disparity += sigma_disparity * gaussian(rng);
    disparity = std::round(disparity / disparity_step) * disparity_step;
    const double measured = focal_baseline / disparity;
    z = (measured >= min_range && measured <= max_range) ? static_cast<float>(measured) : 0.0f;
  }
}

}  // namespace porthos::render
