#include "porthos/api/perception_requests.hpp"

#include "porthos/api/error.hpp"
#include "porthos/api/query_input.hpp"

namespace porthos::api {

namespace {

std::array<double, 3> parse_vector3(const std::string& text, const std::string& name) {
  std::array<double, 3> out{};
  std::size_t begin = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = text.find(',', begin);
    if ((i < 2) == (comma == std::string::npos)) {
      throw Error(ErrorCode::invalid_type,
                  "query parameter '" + name + "' must be three numbers x,y,z");
    }
    out[i] = parse_query_number(text.substr(begin, comma - begin), name);
    begin = comma + 1;
  }
  return out;
}

void require_probability(double value, const char* name) {
  if (!(value > 0.0 && value < 1.0)) {
    throw Error(ErrorCode::out_of_range, std::string(name) + " must be in (0, 1)");
  }
}

}  // namespace

RenderQuery parse_render_query(const std::map<std::string, std::string>& query) {
  QueryReader in(query);
  RenderQuery q;
  q.camera = in.string("camera").value_or(q.camera);
  q.kind = in.string("kind").value_or(q.kind);
  q.width = in.integer("width").value_or(q.width);
  q.height = in.integer("height").value_or(q.height);
  if (const auto lookat = in.string("lookat")) q.lookat = parse_vector3(*lookat, "lookat");
  q.distance = in.number("distance");
  q.azimuth = in.number("azimuth");
  q.elevation = in.number("elevation");
  q.realism = in.boolean("realism");
  q.colormap = in.string("colormap").value_or("");
  in.finish();
  if (q.kind != "rgb" && q.kind != "depth") {
    throw Error(ErrorCode::invalid_value, "kind must be 'rgb' or 'depth', got '" + q.kind + "'");
  }
  if (!q.colormap.empty() && q.colormap != "gray" && q.colormap != "turbo") {
    throw Error(ErrorCode::invalid_value,
                "colormap must be 'gray' or 'turbo' (leave it out for 16-bit millimetres), got '" +
                    q.colormap + "'");
  }
  if (!q.colormap.empty() && q.kind != "depth") {
    throw Error(ErrorCode::invalid_value, "colormap applies to kind=depth only");
  }
  if (q.distance) require_positive(*q.distance, "distance");
  return q;
}

PointCloudQuery parse_pointcloud_query(const std::map<std::string, std::string>& query) {
  QueryReader in(query);
  PointCloudQuery q;
  q.camera = in.string("camera").value_or(q.camera);
  q.frame = in.string("frame").value_or(q.frame);
  q.stride = in.integer("stride").value_or(q.stride);
  q.rgb = in.boolean("rgb").value_or(q.rgb);
  q.width = in.integer("width").value_or(q.width);
  q.height = in.integer("height").value_or(q.height);
  q.realism = in.boolean("realism");
  in.finish();
  if (q.frame != "world" && q.frame != "camera") {
    throw Error(ErrorCode::invalid_value,
                "frame must be 'world' or 'camera', got '" + q.frame + "'");
  }
  if (q.stride < 1 || q.stride > 64) {
    throw Error(ErrorCode::out_of_range, "stride must be in [1, 64]");
  }
  return q;
}

KinectConfigRequest parse_kinect_config(const Json& body) {
  ObjectReader in(body);
  KinectConfigRequest r;
  r.realism = in.optional_boolean("realism");
  r.noise = in.optional_boolean("noise");
  r.min_range = in.optional_number("min_range");
  r.max_range = in.optional_number("max_range");
  r.seed = in.optional_integer("seed");
  in.finish();
  if (r.min_range && *r.min_range < 0.0) {
    throw Error(ErrorCode::out_of_range, "min_range must be >= 0");
  }
  if (r.max_range) require_positive(*r.max_range, "max_range");
  if (r.seed && *r.seed < 0) throw Error(ErrorCode::out_of_range, "seed must be >= 0");
  return r;
}

OctomapConfigRequest parse_octomap_config(const Json& body) {
  ObjectReader in(body);
  OctomapConfigRequest r;
  r.enabled = in.optional_boolean("enabled");
  r.rate_hz = in.optional_number("rate_hz");
  r.resolution = in.optional_number("resolution");
  r.prob_hit = in.optional_number("prob_hit");
  r.prob_miss = in.optional_number("prob_miss");
  r.clamping_min = in.optional_number("clamping_min");
  r.clamping_max = in.optional_number("clamping_max");
  r.max_range = in.optional_number("max_range");
  r.self_filter_padding = in.optional_number("self_filter_padding");
  in.finish();
  if (r.rate_hz && !(*r.rate_hz > 0.0 && *r.rate_hz <= 30.0)) {
    throw Error(ErrorCode::out_of_range, "rate_hz must be in (0, 30]");
  }
  if (r.resolution && !(*r.resolution >= kMinOctomapResolution && *r.resolution <= 1.0)) {
    throw Error(ErrorCode::out_of_range,
                "resolution must be in [" + std::to_string(kMinOctomapResolution) + ", 1] m");
  }
  if (r.prob_hit) require_probability(*r.prob_hit, "prob_hit");
  if (r.prob_miss) require_probability(*r.prob_miss, "prob_miss");
  if (r.clamping_min) require_probability(*r.clamping_min, "clamping_min");
  if (r.clamping_max) require_probability(*r.clamping_max, "clamping_max");
  if (r.max_range && !(*r.max_range > 0.0 && *r.max_range <= kMaxOctomapRange)) {
    throw Error(ErrorCode::out_of_range,
                "max_range must be in (0, " + std::to_string(kMaxOctomapRange) + "] m");
  }
  if (r.self_filter_padding && !(*r.self_filter_padding >= 0.0 && *r.self_filter_padding <= 0.2)) {
    throw Error(ErrorCode::out_of_range, "self_filter_padding must be in [0, 0.2] m");
  }
  return r;
}

}  // namespace porthos::api
