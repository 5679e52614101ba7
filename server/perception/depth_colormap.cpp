#include "perception/depth_colormap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace porthos::perception {

namespace {

constexpr double kGrayNear = 0.125;  // the nearest reading's grey: 32 of 255

std::uint8_t byte(double unit) {
  return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(unit, 0.0, 1.0)));
}

// Turbo (Mikhailov, Google 2019) by its published polynomial fit: perceptually ordered, dark blue
// through green and yellow to dark red.
std::array<std::uint8_t, 3> turbo(double x) {
  const double x2 = x * x, x3 = x2 * x, x4 = x3 * x, x5 = x4 * x;
  const double r = 0.13572138 + 4.61539260 * x - 42.66032258 * x2 + 132.13108234 * x3 -
                   152.94239396 * x4 + 59.28637943 * x5;
  const double g = 0.09140261 + 2.19418839 * x + 4.84296658 * x2 - 14.18503333 * x3 +
                   4.27729857 * x4 + 2.82956604 * x5;
  const double b = 0.10667330 + 12.64194608 * x - 60.58204836 * x2 + 110.36276771 * x3 -
                   89.90310912 * x4 + 27.34824973 * x5;
  return {byte(r), byte(g), byte(b)};
}

}  // namespace

std::vector<std::uint8_t> colorize_depth(const std::vector<float>& depth, DepthColormap colormap,
                                         double near, double far) {
  std::vector<std::uint8_t> rgb(depth.size() * 3, 0);
  const double span = std::max(far - near, 1e-6);
  for (std::size_t k = 0; k < depth.size(); ++k) {
    if (!(depth[k] > 0.0f)) continue;  // no reading: black
    const double x = std::clamp((depth[k] - near) / span, 0.0, 1.0);
    const double grey = kGrayNear + (1.0 - kGrayNear) * x;
    const auto colour = colormap == DepthColormap::turbo
                            ? turbo(x)
                            : std::array{byte(grey), byte(grey), byte(grey)};
    std::copy(colour.begin(), colour.end(), rgb.begin() + static_cast<std::ptrdiff_t>(3 * k));
  }
  return rgb;
}

std::pair<double, double> depth_span(const std::vector<float>& depth) {
  double low = std::numeric_limits<double>::infinity();
  double high = 0.0;
  for (const float d : depth) {
    if (!(d > 0.0f)) continue;
    low = std::min<double>(low, d);
    high = std::max<double>(high, d);
  }
  if (high <= 0.0) return {0.0, 1.0};
  return {low, std::max(high, low + 1e-3)};
}

}  // namespace porthos::perception
