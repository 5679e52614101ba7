#pragma once
// Requests of the perception endpoints: /v1/render, /v1/pointcloud, /v1/kinect/config,
// /v1/octomap/config. Structure is checked here (400); the server checks names and sizes (422).

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "porthos/api/json_input.hpp"

namespace porthos::api {

// GET /v1/render
struct RenderQuery {
  std::string camera = "kinect";  // "overview" is the free camera
  std::string kind = "rgb";       // rgb | depth
  std::int64_t width = 640;
  std::int64_t height = 480;
  // Free ("overview") camera placement; defaults follow the robot.
  std::optional<std::array<double, 3>> lookat;
  std::optional<double> distance;
  std::optional<double> azimuth;
  std::optional<double> elevation;
  std::optional<bool> realism;  // Kinect depth model; default from /v1/kinect/config
  std::string colormap;         // depth for people: "" (16-bit mm), gray | turbo (8-bit RGB)
};
RenderQuery parse_render_query(const std::map<std::string, std::string>& query);

// GET /v1/pointcloud
struct PointCloudQuery {
  std::string camera = "kinect";
  std::string frame = "world";  // world | camera
  std::int64_t stride = 1;
  bool rgb = false;
  std::int64_t width = 640;
  std::int64_t height = 480;
  std::optional<bool> realism;
};
PointCloudQuery parse_pointcloud_query(const std::map<std::string, std::string>& query);

// PUT /v1/kinect/config
struct KinectConfigRequest {
  std::optional<bool> realism;
  std::optional<bool> noise;
  std::optional<double> min_range;
  std::optional<double> max_range;
  std::optional<std::int64_t> seed;
};
KinectConfigRequest parse_kinect_config(const Json& body);

// PUT /v1/octomap/config. Bounded so one frame's integration stays well under a second and the
// tree within memory: rays are at most max_range / resolution cells long.
constexpr double kMinOctomapResolution = 0.02;  // m
constexpr double kMaxOctomapRange = 6.0;        // m (a Kinect sees 4)
struct OctomapConfigRequest {
  std::optional<bool> enabled;
  std::optional<double> rate_hz;
  std::optional<double> resolution;
  std::optional<double> prob_hit;
  std::optional<double> prob_miss;
  std::optional<double> clamping_min;
  std::optional<double> clamping_max;
  std::optional<double> max_range;
  std::optional<double> self_filter_padding;
};
OctomapConfigRequest parse_octomap_config(const Json& body);

}  // namespace porthos::api
