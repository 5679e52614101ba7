#include "perception/png.hpp"

#include <cmath>
#include <stdexcept>

#include <png.h>

namespace porthos::perception {

namespace {

void append(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

void flush(png_structp) {}

[[noreturn]] void raise(png_structp, png_const_charp message) {
  throw std::runtime_error(std::string("libpng: ") + message);
}

void warn(png_structp, png_const_charp) {}

// Writes rows of `row_bytes` each; `bit_depth` 8 or 16 (16-bit samples given big-endian).
std::string encode(const std::uint8_t* rows, int width, int height, int color_type, int bit_depth,
                   std::size_t row_bytes) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("empty image");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, raise, warn);
  if (png == nullptr) throw std::runtime_error("libpng: out of memory");
  png_infop info = png_create_info_struct(png);
  std::string out;
  try {
    if (info == nullptr) throw std::runtime_error("libpng: out of memory");
    png_set_write_fn(png, &out, append, flush);
    png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 1);
    png_set_filter(png, 0, PNG_FILTER_SUB);
    png_write_info(png, info);
    for (int y = 0; y < height; ++y) {
      png_write_row(png, const_cast<png_bytep>(rows + static_cast<std::size_t>(y) * row_bytes));
    }
    png_write_end(png, nullptr);
  } catch (...) {
    png_destroy_write_struct(&png, &info);
    throw;
  }
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace

std::string encode_png_rgb8(const std::vector<std::uint8_t>& rgb, int width, int height) {
  if (rgb.size() != static_cast<std::size_t>(width) * height * 3) {
    throw std::invalid_argument("rgb buffer size does not match the image");
  }
  return encode(rgb.data(), width, height, PNG_COLOR_TYPE_RGB, 8,
                static_cast<std::size_t>(width) * 3);
}

std::string encode_png_gray16(const std::vector<std::uint16_t>& gray, int width, int height) {
  if (gray.size() != static_cast<std::size_t>(width) * height) {
    throw std::invalid_argument("gray buffer size does not match the image");
  }
  std::vector<std::uint8_t> big_endian(gray.size() * 2);
  for (std::size_t i = 0; i < gray.size(); ++i) {
    big_endian[2 * i] = static_cast<std::uint8_t>(gray[i] >> 8);
    big_endian[2 * i + 1] = static_cast<std::uint8_t>(gray[i] & 0xFF);
  }
  return encode(big_endian.data(), width, height, PNG_COLOR_TYPE_GRAY, 16,
                static_cast<std::size_t>(width) * 2);
}

std::vector<std::uint16_t> depth_to_millimetres(const std::vector<float>& depth) {
  std::vector<std::uint16_t> mm(depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const double value = std::round(depth[i] * 1000.0);
    mm[i] = value <= 0.0 ? 0 : value >= 65535.0 ? 65535 : static_cast<std::uint16_t>(value);
  }
  return mm;
}

}  // namespace porthos::perception
