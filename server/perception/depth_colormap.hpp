#pragma once
// Depth images a person can look at (GET /v1/render?kind=depth&colormap=...): metric depth mapped
// to 8-bit RGB over [near, far], near dark/blue, far bright/red; no reading (0) is black. The
// 16-bit metric PNG stays what programs should read.

#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

namespace porthos::perception {

enum class DepthColormap { gray, turbo };

// `depth` in metres (0 = no reading), row-major; returns width * height * 3 bytes.
// Gray maps near to dark grey (never black, which is "no reading") and far to white.
std::vector<std::uint8_t> colorize_depth(const std::vector<float>& depth, DepthColormap colormap,
                                         double near, double far);

// The nearest and farthest readings of `depth` (0, 1 when it has none).
std::pair<double, double> depth_span(const std::vector<float>& depth);

}  // namespace porthos::perception
