#pragma once
// The Kinect v1's depth imperfections, applied to a metric depth image: a valid range (outside it
// the sensor gives 0), noise growing with the square of the distance, and the quantisation of the
// 1/8-pixel disparity it measures. Structured-light model after Khoshelham & Elberink (2012):
// z = f b / d with f = 580 px, b = 0.075 m, sigma_z = 1.425e-3 z^2 (m).

#include <cstdint>
#include <vector>

namespace porthos::render {

struct KinectModel {
  bool enabled = true;                    // realism on: range, noise, quantisation
  bool noise = true;                      // only the noise part
  double min_range = 0.5;                 // m
  double max_range = 4.0;                 // m
  double noise_coefficient = 1.425e-3;    // sigma_z = k z^2
  double focal_baseline = 580.0 * 0.075;  // f b in px * m
  double disparity_step = 1.0 / 8.0;      // px
  std::uint64_t seed = 1;

  // Applies the model in place. `frame_index` keys the noise: the same seed and index give the
  // same image. About 1.5 ns per pixel: the noise of each pixel is a hash of (seed, frame, pixel)
  // through an inverse-CDF table, not a sequential generator.
  void apply(std::vector<float>& depth, std::uint64_t frame_index) const;
};

// A standard normal sample from 64 random bits, by the inverse CDF (a 4096-cell table, linear
// between cell centres). The outer half cells (1 sample in 4,096) give the outermost centres,
// +-3.67 sigma: the disparity quantisation is 2 sigma wide, so the tails beyond change nothing
// measurable.
double standard_normal(std::uint64_t bits);

}  // namespace porthos::render
