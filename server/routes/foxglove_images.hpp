#pragma once
// The Kinect's images as Foxglove messages (JSON encoding, so `data` is base64): foxglove.RawImage
// for the colour ("rgb8") and the depth ("16UC1", millimetres, 0 = no reading, the units of GET
// /v1/render?kind=depth), and foxglove.CameraCalibration for both (a pinhole without distortion).
// All in frame "kinect_optical" (z forward, y down), stamped with the simulated time of the
// rendered state.

#include <string>

#include "render/frame.hpp"

namespace porthos::routes {

std::string rgb_image_json(const render::Frame& frame);
std::string depth_image_json(const render::Frame& frame);  // frame.depth in metres
std::string camera_calibration_json(const render::Frame& frame);

// The channels' JSON Schemas.
std::string raw_image_schema();
std::string camera_calibration_schema();

// RFC 4648 base64 of `bytes` (with padding).
std::string base64(const void* bytes, std::size_t size);

}  // namespace porthos::routes
