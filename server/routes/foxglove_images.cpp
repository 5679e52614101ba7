#include "routes/foxglove_images.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "perception/png.hpp"
#include "routes/foxglove_messages.hpp"

namespace porthos::routes {

using nlohmann::json;

namespace {

constexpr const char* kOpticalFrame = "kinect_optical";

std::string raw_image(const render::Frame& frame, const char* encoding, int bytes_per_pixel,
                      const void* data) {
  const std::size_t size = static_cast<std::size_t>(frame.width) * frame.height * bytes_per_pixel;
  // The base64 text is spliced in rather than put in a json value: dump() would scan it again.
  json header = {{"timestamp", foxglove_time(frame.sim_time)},
                 {"frame_id", kOpticalFrame},
                 {"width", frame.width},
                 {"height", frame.height},
                 {"encoding", encoding},
                 {"step", frame.width * bytes_per_pixel},
                 {"data", ""}};
  std::string text = header.dump();
  const auto at = text.rfind(R"("data":"")");
  text.insert(at + 8, base64(data, size));
  return text;
}

json number_schema() { return {{"type", "number"}}; }

// What every image message of the Kinect starts with.
json image_header_schema() {
  return {{"timestamp", foxglove_time_schema()},
          {"frame_id", {{"type", "string"}}},
          {"width", {{"type", "integer"}}},
          {"height", {{"type", "integer"}}}};
}

json numbers_schema(int count) {
  return {{"type", "array"}, {"items", number_schema()}, {"minItems", count}, {"maxItems", count}};
}

}  // namespace

std::string base64(const void* bytes, std::size_t size) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* in = static_cast<const std::uint8_t*>(bytes);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t k = 0;
  for (; k + 3 <= size; k += 3) {
    const std::uint32_t v = (in[k] << 16) | (in[k + 1] << 8) | in[k + 2];
    for (int shift = 18; shift >= 0; shift -= 6) out.push_back(kAlphabet[(v >> shift) & 63]);
  }
  if (const std::size_t rest = size - k; rest > 0) {
    const std::uint32_t v = (in[k] << 16) | (rest == 2 ? in[k + 1] << 8 : 0);
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(rest == 2 ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

std::string rgb_image_json(const render::Frame& frame) {
  return raw_image(frame, "rgb8", 3, frame.rgb.data());
}

std::string depth_image_json(const render::Frame& frame) {
  const std::vector<std::uint16_t> millimetres = perception::depth_to_millimetres(frame.depth);
  return raw_image(frame, "16UC1", 2, millimetres.data());  // little-endian, as the schema says
}

std::string camera_calibration_json(const render::Frame& frame) {
  // ROS/OpenCV put pixel centres at integers; the renderer's intrinsics put them at +0.5.
  auto k = frame.intrinsics;
  k.cx -= 0.5;
  k.cy -= 0.5;
  return json({{"timestamp", foxglove_time(frame.sim_time)},
               {"frame_id", kOpticalFrame},
               {"width", frame.width},
               {"height", frame.height},
               {"distortion_model", "plumb_bob"},
               {"D", {0.0, 0.0, 0.0, 0.0, 0.0}},
               {"K", {k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0}},
               {"R", {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}},
               {"P", {k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0}}})
      .dump();
}

std::string raw_image_schema() {
  json properties = image_header_schema();
  properties["encoding"] = {{"type", "string"}};
  properties["step"] = {{"type", "integer"}};
  properties["data"] = {{"type", "string"}, {"contentEncoding", "base64"}};
  return json({{"type", "object"}, {"properties", properties}}).dump();
}

std::string camera_calibration_schema() {
  json properties = image_header_schema();
  properties["distortion_model"] = {{"type", "string"}};
  properties["D"] = {{"type", "array"}, {"items", number_schema()}};
  properties["K"] = numbers_schema(9);
  properties["R"] = numbers_schema(9);
  properties["P"] = numbers_schema(12);
  return json({{"type", "object"}, {"properties", properties}}).dump();
}

}  // namespace porthos::routes
