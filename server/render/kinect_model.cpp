#include "render/kinect_model.hpp"

#include <array>
#include <cmath>

namespace porthos::render {

namespace {

constexpr int kTableBits = 12;
constexpr int kTableSize = 1 << kTableBits;

// The standard normal's quantiles at the centres of kTableSize equal-probability cells, by Newton
// steps on erfc from the previous entry (the table is built once).
std::array<double, kTableSize> normal_quantiles() {
  std::array<double, kTableSize> table{};
  double x = -3.7;
  for (int i = 0; i < kTableSize; ++i) {
    const double p = (i + 0.5) / kTableSize;
    for (int step = 0; step < 8; ++step) {
      const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
      const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI);
      x -= (cdf - p) / pdf;
    }
    table[i] = x;
  }
  return table;
}

// SplitMix64's finaliser: a well-mixed 64-bit hash of a counter.
std::uint64_t mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

const std::array<double, kTableSize>& quantile_table() {
  static const auto table = normal_quantiles();
  return table;
}

// The top bits choose a cell, the next 32 where in it; between cell centres, linear. Inline into
// the per-pixel loop (and its SSE4.1 clone).
inline double sample(const std::array<double, kTableSize>& table, std::uint64_t bits) {
  const double u = static_cast<double>(bits >> (64 - kTableBits - 32)) * 0x1p-32 - 0.5;
  const int i = static_cast<int>(std::floor(u));
  if (i < 0) return table[0];
  if (i >= kTableSize - 1) return table[kTableSize - 1];
  const double f = u - i;
  return table[i] + f * (table[i + 1] - table[i]);
}

}  // namespace

double standard_normal(std::uint64_t bits) { return sample(quantile_table(), bits); }

namespace {

// The per-pixel loop, cloned for SSE4.1, where std::floor is one instruction instead of a libm
// call (~3x faster). A free function of this file: clang 14 does not emit a member function's
// clones for callers in other files.
__attribute__((target_clones("sse4.1", "default"))) void apply_model(const KinectModel& model,
                                                                     std::vector<float>& depth,
                                                                     std::uint64_t key) {
  const double sigma_disparity = model.noise_coefficient * model.focal_baseline;  // px
  const auto& table = quantile_table();
  for (std::size_t index = 0; index < depth.size(); ++index) {
    float& z = depth[index];
    if (!(z >= model.min_range && z <= model.max_range)) {
      z = 0.0f;
      continue;
    }
    double disparity = model.focal_baseline / z;
    if (model.noise) disparity += sigma_disparity * sample(table, mix(key ^ index));
    // Disparities are positive: floor(x + 0.5) rounds to the nearest step.
    disparity = std::floor(disparity / model.disparity_step + 0.5) * model.disparity_step;
    const double measured = model.focal_baseline / disparity;
    z = (measured >= model.min_range && measured <= model.max_range) ? static_cast<float>(measured)
                                                                     : 0.0f;
  }
}

}  // namespace

void KinectModel::apply(std::vector<float>& depth, std::uint64_t frame_index) const {
  if (!enabled) return;
  // Noise keyed by (seed, frame, pixel): the same image for the same key, in any pixel order.
  apply_model(*this, depth, mix(seed * 0x9E3779B97F4A7C15ULL + frame_index));
}

}  // namespace porthos::render
