#pragma once
// PNG encoding with libpng: 8-bit RGB and 16-bit grayscale (the Kinect's depth-in-millimetres
// convention). Fast zlib settings: images are made to be served, many per second.

#include <cstdint>
#include <string>
#include <vector>

namespace porthos::perception {

std::string encode_png_rgb8(const std::vector<std::uint8_t>& rgb, int width, int height);
std::string encode_png_gray16(const std::vector<std::uint16_t>& gray, int width, int height);

// Metric depth (m, 0 = none) to millimetres, saturating at 65535.
std::vector<std::uint16_t> depth_to_millimetres(const std::vector<float>& depth);

}  // namespace porthos::perception
