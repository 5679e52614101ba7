#pragma once
// What a render request asks for and what it produced.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace porthos::render {

// A model camera by id, or MuJoCo's free camera orbiting a point (the "overview" camera).
struct CameraView {
  int camera_id = -1;  // -1: free camera
  std::array<double, 3> lookat{0.0, 0.0, 0.4};
  double distance = 3.0;
  double azimuth = 135.0;    // degrees
  double elevation = -25.0;  // degrees
};

struct RenderRequest {
  CameraView view;
  int width = 640;
  int height = 480;
  bool rgb = true;
  bool depth = true;
};

// Pinhole intrinsics of the rendered image (pixels; square pixels, principal point centred).
struct Intrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

// Pose of the camera's optical frame (x right, y down, z forward) in the world.
struct CameraPose {
  std::array<double, 3> position{};
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major, columns = axes
};

struct Frame {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, rows top to bottom
  std::vector<float> depth;       // metres along the optical axis; 0 = no return
  Intrinsics intrinsics;
  CameraPose camera;
  double near = 0.0;
  double far = 0.0;
  double sim_time = 0.0;
  std::uint64_t step = 0;
  double render_ms = 0.0;
};

}  // namespace porthos::render
